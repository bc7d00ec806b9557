# Stick with a bar to one side at its tip (unseen; similar to the trained tools).
name: L
segments:
  - {length: 0.20, width: 0.02, x: 0.0, y: 0.0, angle: 0}
  - {length: 0.08, width: 0.02, x: 0.20, y: 0.0, angle: 90}
