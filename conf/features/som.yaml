# Self-organising map baseline: a 5x5 map gives 25 features, the DNN's width. The paper
# compared two map sizes (lost in its text): sweep features.som.rows/cols and set
# features.n_features to their product. Settings: SOMConfig (tba/config.py).
kind: som
n_features: 25  # rows * cols
