# The paper's MTRNN: 98 body nodes and 5 PB nodes. Sizes, time constants and training
# settings are declared once, in MTRNNConfig (tba/config.py); a variant network is a file
# beside this one that overrides some of them (`tba mtrnn=mynet`).
