# @package _global_
# Fig. 14's contact-only babbling (babble.select=contact) at tiny scale: 2 sequences per pose
# leave the body one contact sequence to train on and none to hold out, so this experiment
# babbles 5 per pose and holds out 30 % at this scale.
babble:
  sequences_per_pose: 5
split:
  heldout_fraction: 0.3
