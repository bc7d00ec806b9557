# Stick splitting into two prongs (unseen; dissimilar). The paper's glyph for this tool
# is lost in its text: Y is our assumption.
name: Y
segments:
  - {length: 0.14, width: 0.02, x: 0.0, y: 0.0, angle: 0}
  - {length: 0.10, width: 0.02, x: 0.14, y: 0.0, angle: 35}
  - {length: 0.10, width: 0.02, x: 0.14, y: 0.0, angle: -35}
