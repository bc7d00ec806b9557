# An open C of three segments, its back held in the hand and its mouth facing away from 4.2 cm wide: 1.5 px at the camera's 2.75 cm per pixel.
# it (unseen; dissimilar).
name: C
segments:
  - {length: 0.09, width: 0.042, x: 0.0, y: -0.045, angle: 90}
  - {length: 0.09, width: 0.042, x: 0.0, y: 0.045, angle: 0}
  - {length: 0.09, width: 0.042, x: 0.0, y: -0.045, angle: 0}
