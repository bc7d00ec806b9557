# Issue 36's recipe 2 (beyond the paper): the body learns where objects move. After the
# bare-hand body phase, the tools phase tunes W and b on the trained tools' sequences (bare,
# I, T) beside one PB per trained tool, Nishide et al.'s joint learning of body and tool; the
# body is then frozen, and the unseen tools' PB is recognised on it as in the paper.
tools_body: tuned
pb_per: tool
