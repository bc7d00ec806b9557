# Issue 36's recipe 3 (beyond the paper): the object's position weighted in the body's loss,
# the squared miss of the object's position the predicted features imply (mtrnn.object_weight),
# as much as the features' mean error. The features are trained closed loop already (mtrnn.feedback_features=1: a rollout
# loss over the whole motion), the multi-step training the recipe asks for.
object_weight: 1.0
