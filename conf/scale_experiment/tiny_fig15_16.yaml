# @package _global_
# Figs 15-16's contact-only babbling (as Fig. 14's) (babble.select=contact) at tiny scale: 2 sequences per pose
# leave the body one contact sequence to train on and none to hold out, so this experiment
# babbles 8 per pose and holds out 30 % at this scale (seeds 0-2: 3-5 training and 2-4
# held-out contact sequences for the body; 5 per pose left seed 0 none held out).
babble:
  sequences_per_pose: 8
split:
  heldout_fraction: 0.3
