# The paper's training (`tba mtrnn=paper`): every IO unit trained with feedback rate 0.5, the
# joints weighted as 3 of 28 outputs, no prior on Cs(0), the last epoch's weights kept, and
# the time constants and learning rate assumed before the body was trained for its use (the
# paper's own are lost). The default trains the body for how it is used instead
# (docs/method.md, "Body model").
tau_io: 2.0
tau_fast: 5.0
lr: 1.0e-3
feedback_features: null
joint_weight: 1.0
cs0_penalty: 0.0
validation_fraction: 0.0
select_every: 0
