# Deep sand-glass autoencoder: 768-1000-500-250-25 and its mirror, logistic units, trained
# with Adam (features.optimizer, default adam; =hf for the paper's Hessian-free optimisation).
# Its settings are declared in FeaturesConfig, AdamConfig and HFConfig (tba/config.py).
kind: dnn
n_features: 25  # paper: 25 image features
