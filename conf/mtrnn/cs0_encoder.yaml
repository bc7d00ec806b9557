# Issue 36's recipe 4, its other half (beyond the paper): the slow context starts at E x(0), a
# linear encoder of the first frame learnt with the body's weights, in place of a per-sequence
# Cs(0); with zero_cs0's residual feature units and the joints weighted as one feature, so the
# two differ in the start state alone.
cs0_encoder: true
residual: true
joint_weight: 1.0
