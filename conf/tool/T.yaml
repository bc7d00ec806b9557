# Stick with a crossbar centred at its tip (trained).
name: T
segments:
  - {length: 0.20, width: 0.02, x: 0.0, y: 0.0, angle: 0}
  - {length: 0.12, width: 0.02, x: 0.20, y: -0.06, angle: 90}
