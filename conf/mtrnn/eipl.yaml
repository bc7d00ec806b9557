# The Ogata lab's training of this model family today (EIPL; beyond the paper): full teacher
# forcing on noisy inputs, the targets clean, joints weighted 1.0 against 0.1 per image
# feature, Adam at 1e-3, the checkpoint with the lowest held-out error kept (the schema's
# model selection). EIPL trains in batches of 5 sequences; this keeps the full batch, so that
# an epoch is one update over every training sequence as in the other trainings.
feedback: 0.0
feedback_features: 0.0
input_noise: 0.1
joint_weight: 10.0
lr: 1.0e-3
