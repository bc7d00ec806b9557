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
lr: 1.0e-3  # Adam, body weights and Cs(0)
pb_lr: 1.0e-2  # Adam, PB values and weights (tools phase, recognition)
body_epochs: 3000
pb_epochs: 2000
recognition_epochs: 1000
heldout_fraction: 0.1
# Where a tool sequence's Cs(0) comes from in the tools and recognition phases. The same
# seed moves the arm the same way with every tool, so "body" gives each tool sequence the
# Cs(0) of the bare-hand sequence with the same motion (learnt, or recognised for held-out
# ones) and trains only PB, as the paper's phase 2 does; "learn" fits Cs(0) next to PB.
tools_cs0: body
pb_tools: [bare, I, T]
recognize_tools: [L, J, Y, C]
seed: 0
record_sequences: 2
