# Spatial autoencoder (beyond the paper): convolutions, a spatial softmax per map, and 12
# keypoints' (x, y) as the 24 features; the decoder redraws the image from a blob at each.
# Its features place the object where the DNN's cannot (docs/method.md, "Features").
# Settings: SpatialConfig (tba/config.py).
kind: spatial
n_features: 24
