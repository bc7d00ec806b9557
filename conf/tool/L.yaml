# Stick with a bar to one side at its tip (unseen; similar to the trained tools). 4.2 cm wide: 1.5 px at the camera's 2.75 cm per pixel.
name: L
segments:
  - {length: 0.14, width: 0.042}
  - {length: 0.12, width: 0.042, x: 0.14, y: 0.0, angle: 90}
