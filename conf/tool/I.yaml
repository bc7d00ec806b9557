# Straight stick (trained).
name: I
segments:
  - {length: 0.20, width: 0.02, x: 0.0, y: 0.0, angle: 0}
