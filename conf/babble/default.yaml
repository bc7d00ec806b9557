# Body babbling protocol (DESIGN.md section 4). Angles are radians of the moving joints,
# in the scene's order: shoulder_yaw, elbow, wrist_yaw.
sequences_per_pose: 75  # paper; the scale group overrides it
initial_poses:
  - [0.0, 1.35, 0.0]  # hand and tool to the left of the object
  - [-1.0, 0.9, 0.0]  # to its right
pose_low: [-1.2, 0.4, -1.0]
pose_high: [0.2, 1.9, 1.0]
random_poses: 2  # initial -> pose 2 -> pose 3
samples: 30
sample_period_s: 0.2  # 30 samples every 0.2 s: the paper's 6 s
control_period_s: 0.01
workers: 0  # processes; 0 = one per core
chunk: 5
select: all  # all | contact: the sequences later stages learn from (paper Fig 13 vs 14)
