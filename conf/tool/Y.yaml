# Stick splitting into two prongs (unseen; dissimilar). The paper's glyph for this tool 4.2 cm wide: 1.5 px at the camera's 2.75 cm per pixel.
# is lost in its text: Y is our assumption.
name: Y
segments:
  - {length: 0.1, width: 0.042}
  - {length: 0.1, width: 0.042, x: 0.1, y: 0.0, angle: 30}
  - {length: 0.1, width: 0.042, x: 0.1, y: 0.0, angle: -30}
