# The bare hand: no tool segments.
name: bare
segments: []
