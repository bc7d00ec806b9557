# The goal-image planner (tba/model/plan.py): BPTT on Cs(0) and PB through the closed loop,
# every weight fixed. Settings are declared, with their meaning, in PlanConfig (tba/config.py).
