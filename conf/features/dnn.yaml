# Deep sand-glass autoencoder: 768-1000-500-250-25 and its mirror, logistic units, trained
# with Hessian-free optimisation (features.optimizer=adam for the comparison optimiser).
# Its settings are declared in FeaturesConfig and HFConfig (tba/config.py).
kind: dnn
n_features: 25  # paper: 25 image features
