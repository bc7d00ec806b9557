# Issue 36's recipe 4 (beyond the paper): the slow context starts at zero in every sequence
# (EIPL's initial state), so no per-sequence Cs(0) can store how the motion went and the
# features must follow the joints; with residual feature units and the joints weighted as one
# feature, the combination that placed a planted push's disc at 0.65x "it stays"
# (docs/method.md, "A planted push").
zero_cs0: true
residual: true
joint_weight: 1.0
