# An open C of three segments, its back held in the hand and its mouth facing away from
# it (unseen; dissimilar).
name: C
segments:
  - {length: 0.14, width: 0.02, x: 0.0, y: -0.07, angle: 90}
  - {length: 0.14, width: 0.02, x: 0.0, y: 0.07, angle: 0}
  - {length: 0.14, width: 0.02, x: 0.0, y: -0.07, angle: 0}
