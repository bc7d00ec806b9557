# Issue 46 (beyond the paper): the recipe that carries a tool's push into the pipeline's body on
# spatial features (docs/method.md, "The forward-model ladder"): the GRU body of `mtrnn=gru`,
# whose weights the tools phase tunes on the trained tools' sequences beside one PB per trained
# tool (`mtrnn=with_tools`); the unseen tools' PB is then recognised on the frozen result.
defaults:
  - gru
  - with_tools
  - _self_
