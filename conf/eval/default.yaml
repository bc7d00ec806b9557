# Goal sets for `tba stage=evaluate` (the stage follows; tba.sim.goals builds the sets):
# episodes babbled with eval.goal_seed for each of eval.tools, kept when the object moved at
# least eval.min_displacement_px. Every key is declared, with its meaning, in EvalConfig
# (tba/config.py); e.g. untrained object positions (Fig. 22): `eval.object_offset=[0.0,0.2]`.
