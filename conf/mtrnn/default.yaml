# MTRNN with parametric bias (DESIGN.md section 6). The paper gives 98 body nodes and 5 PB
# nodes; the split and the time constants are assumed: IO 28 (25 features + 3 joints,
# tau 2), fast context 60 (tau 5), slow context 10 (tau 70).
fast: 60
slow: 10
pb: 5
tau_io: 2.0
tau_fast: 5.0
tau_slow: 70.0
feedback: 0.5  # assumed: the paper trains with 0 < a < 1 and generates closed loop (a = 1)
lr: 1.0e-3
body_epochs: 3000
pb_epochs: 2000
recognition_epochs: 1000
heldout_fraction: 0.1
pb_tools: [bare, I, T]
recognize_tools: [L, J, Y, C]
seed: 0
record_sequences: 2
