# Stick ending in a hook that points back towards the hand (unseen; dissimilar).
name: J
segments:
  - {length: 0.20, width: 0.02, x: 0.0, y: 0.0, angle: 0}
  - {length: 0.08, width: 0.02, x: 0.20, y: 0.0, angle: 90}
  - {length: 0.08, width: 0.02, x: 0.20, y: 0.08, angle: 180}
