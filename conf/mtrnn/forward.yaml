# Issue 46 (beyond the paper): the body trained as the forward model the ladder measures
# (docs/method.md, "The forward-model ladder"): the slow context starts at zero (no per-sequence
# Cs(0) to store an outcome the joints cannot recover), the joints fully teacher-forced in
# training as in use and weighted almost nothing (a forward model is given them), and each
# feature unit predicts its change since the first frame. The paper's planner (plan.space=cs0)
# has only PB left to search on it; the motion search (plan.space=motion) is what it is for.
zero_cs0: true
feedback: 0.0
joint_weight: 0.01
displacement: true
