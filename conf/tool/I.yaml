# Straight stick (trained): longer than the other shafts, so that the camera sees it past the hand. 4.2 cm wide: 1.5 px at the camera's 2.75 cm per pixel.
name: I
segments:
  - {length: 0.20, width: 0.042}
