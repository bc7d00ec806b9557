# Stick ending in a hook that points back towards the hand (unseen; dissimilar). 4.2 cm wide: 1.5 px at the camera's 2.75 cm per pixel.
name: J
segments:
  - {length: 0.14, width: 0.042}
  - {length: 0.08, width: 0.042, x: 0.14, y: 0.0, angle: 90}
  - {length: 0.08, width: 0.042, x: 0.14, y: 0.08, angle: 180}
