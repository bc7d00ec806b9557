# Stick with a crossbar centred at its tip (trained). 4.2 cm wide: 1.5 px at the camera's 2.75 cm per pixel.
name: T
segments:
  - {length: 0.14, width: 0.042}
  - {length: 0.16, width: 0.042, x: 0.14, y: -0.08, angle: 90}
