common:
  babble.chunk: '5'
  babble.control_period_s: '0.01'
  babble.initial_poses: '[[0.0, 1.35, 0.0], [-1.0, 0.9, 0.0]]'
  babble.motions: tools
  babble.object_spread: '[0.08, 0.14]'
  babble.pose_high: '[0.2, 1.9, 1.0]'
  babble.pose_low: '[-1.2, 0.4, -1.0]'
  babble.random_poses: '2'
  babble.sample_period_s: '0.2'
  babble.samples: '30'
  babble.select_min_px: '4.0'
  babble.sequences_per_pose: '75'
  babble.workers: '0'
  eval.compare_also: '[]'
  eval.example_goals: '3'
  eval.goals_per_tool: '100'
  eval.gp_candidates: '512'
  eval.gp_std_weight: '1.0'
  eval.headline_radii: '[2.0, 4.0]'
  eval.initial_poses: '[]'
  eval.min_displacement_px: '2.0'
  eval.min_seen_fraction: '0.5'
  eval.oracle_candidates: '32'
  eval.oracle_goals_per_tool: '20'
  eval.outcome_candidates: '256'
  eval.outcome_trees: '300'
  eval.radii: '[0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0]'
  eval.visible_margin_px: None
  features.adam.batch: '128'
  features.adam.epochs: '130'
  features.adam.lr: '0.001'
  features.adam.object_weight: '0.0'
  features.adam.weight_decay: '0.0'
  features.eval_every: '1'
  features.eval_tools: '[''L'', ''J'', ''Y'', ''C'']'
  features.hf.armijo: '0.01'
  features.hf.backtrack: '1.3'
  features.hf.boost: '1.5'
  features.hf.cg_eps: '0.0005'
  features.hf.curv_batch: '100'
  features.hf.damping: '10.0'
  features.hf.drop: '0.6666666666666666'
  features.hf.grad_batch: '1000'
  features.hf.iterations: '220'
  features.hf.line_search_shrink: '0.8'
  features.hf.line_search_steps: '20'
  features.hf.max_cg: '30'
  features.hf.precond_cases: '256'
  features.hf.precond_exponent: '0.75'
  features.hf.warm_decay: '0.95'
  features.hf.weight_decay: 2e-05
  features.hidden: '[1000, 500, 250]'
  features.init: sparse
  features.linear_code: 'True'
  features.n_features: '25'
  features.optimizer: adam
  features.record_sequences: '2'
  features.som.cols: '5'
  features.som.iterations: '30'
  features.som.rows: '5'
  features.som.sigma_end: '0.5'
  features.som.sigma_start: '0.0'
  features.spatial.batch: '128'
  features.spatial.channels: '[16, 16]'
  features.spatial.epochs: '12'
  features.spatial.keypoints: '12'
  features.spatial.lr: '0.002'
  features.spatial.object_weight: '100.0'
  features.spatial.sigma_px: '1.3'
  features.time_budget_s: '0.0'
  features.tools: '[''bare'', ''I'', ''T'']'
  goal_image: None
  ladder.cell: gru
  ladder.epochs: '3000'
  ladder.heldout_per_pose: None
  ladder.hidden: '64'
  ladder.k: '5'
  ladder.lr: '0.003'
  ladder.moved_px: '2.0'
  ladder.position_epochs: '3000'
  ladder.still_px: '0.5'
  mtrnn.body_batch: '0'
  mtrnn.body_epochs: '20000'
  mtrnn.body_motions: own
  mtrnn.body_select: all
  mtrnn.body_sequences: None
  mtrnn.cell: mtrnn
  mtrnn.cs0_encoder: 'False'
  mtrnn.cs0_penalty: '0.0'
  mtrnn.displacement: 'False'
  mtrnn.fast: '60'
  mtrnn.feedback: '0.5'
  mtrnn.feedback_features: '1.0'
  mtrnn.input_noise: '0.0'
  mtrnn.joint_weight: '8.0'
  mtrnn.lr: '0.003'
  mtrnn.object_weight: '0.0'
  mtrnn.pb: '5'
  mtrnn.pb_epochs: '2000'
  mtrnn.pb_lr: '0.01'
  mtrnn.pb_per: sequence
  mtrnn.pb_tools: '[''bare'', ''I'', ''T'']'
  mtrnn.prefix_steps: '5'
  mtrnn.recognition_epochs: '1000'
  mtrnn.recognize_tools: '[''L'', ''J'', ''Y'', ''C'']'
  mtrnn.record_sequences: '2'
  mtrnn.residual: 'False'
  mtrnn.select_every: '500'
  mtrnn.select_recognition_epochs: '200'
  mtrnn.slow: '10'
  mtrnn.start_input: 'False'
  mtrnn.tau_fast: '1.0'
  mtrnn.tau_io: '1.0'
  mtrnn.tau_slow: '70.0'
  mtrnn.tools_body: frozen
  mtrnn.tools_cs0: shared
  mtrnn.validation_fraction: '0.1'
  mtrnn.zero_cs0: 'False'
  paths.cache: cache
  plan.batch: '100'
  plan.candidates: '64'
  plan.cem_iterations: '4'
  plan.elite: '8'
  plan.iterations: '25'
  plan.loss_steps: '1'
  plan.lr: '0.05'
  plan.optimise: '[''cs0'', ''pb'']'
  plan.prior: '0.1'
  plan.replan_every: '5'
  plan.replan_iterations: '25'
  plan.restarts: '4'
  plan.space: cs0
  report.allow_mixed_commits: 'False'
  report.commit: None
  report.experiments: '[''fig10_12'', ''fig13'', ''fig14'', ''fig15_16'', ''fig17'', ''fig18_22'', ''fig23'']'
  report.name: generated
  report.note: None
  report.root: reports
  report.scale: None
  report.seeds: None
  scene.arm.armature: '0.02'
  scene.arm.damping: '0.5'
  scene.arm.forearm_length: '0.24'
  scene.arm.forearm_radius: '0.03'
  scene.arm.gray: '0.8'
  scene.arm.hand_drop: '0.1'
  scene.arm.hand_gray: '0.85'
  scene.arm.hand_length: '0.08'
  scene.arm.hand_width: '0.07'
  scene.arm.joints: '[{''name'': ''shoulder_yaw'', ''body'': ''upper_arm'', ''axis'': [0.0, 0.0, 1.0], ''range'': [-1.57,
    0.7], ''moving'': True, ''fixed'': 0.0, ''kp'': 400.0, ''kv'': 20.0}, {''name'': ''shoulder_pitch'', ''body'': ''upper_arm'',
    ''axis'': [0.0, -1.0, 0.0], ''range'': [-1.0, 1.5], ''moving'': False, ''fixed'': 0.0, ''kp'': 400.0, ''kv'': 20.0}, {''name'':
    ''shoulder_roll'', ''body'': ''upper_arm'', ''axis'': [1.0, 0.0, 0.0], ''range'': [-1.2, 1.2], ''moving'': False, ''fixed'':
    0.0, ''kp'': 400.0, ''kv'': 20.0}, {''name'': ''elbow'', ''body'': ''forearm'', ''axis'': [0.0, 0.0, 1.0], ''range'':
    [0.0, 2.4], ''moving'': True, ''fixed'': 0.0, ''kp'': 400.0, ''kv'': 20.0}, {''name'': ''forearm_roll'', ''body'': ''forearm'',
    ''axis'': [1.0, 0.0, 0.0], ''range'': [-1.4, 1.4], ''moving'': False, ''fixed'': 0.0, ''kp'': 400.0, ''kv'': 20.0}, {''name'':
    ''wrist_yaw'', ''body'': ''hand'', ''axis'': [0.0, 0.0, 1.0], ''range'': [-1.2, 1.2], ''moving'': True, ''fixed'': 0.0,
    ''kp'': 200.0, ''kv'': 10.0}, {''name'': ''wrist_pitch'', ''body'': ''hand'', ''axis'': [0.0, -1.0, 0.0], ''range'': [-0.4,
    0.6], ''moving'': False, ''fixed'': 0.0, ''kp'': 400.0, ''kv'': 20.0}]'
  scene.arm.link_mass: '[2.0, 1.2, 0.4]'
  scene.arm.shoulder: '[0.0, -0.2, 0.13]'
  scene.arm.upper_arm_length: '0.28'
  scene.arm.upper_arm_radius: '0.035'
  scene.camera.fovy: '36.0'
  scene.camera.height: '24'
  scene.camera.pos: '[0.42, -0.145, 1.0]'
  scene.camera.supersample: '4'
  scene.camera.target: '[0.5, -0.145, 0.0]'
  scene.camera.width: '32'
  scene.desk.center: '[0.45, -0.1]'
  scene.desk.floor_z: '-0.75'
  scene.desk.gray: '0.4'
  scene.desk.half_size: '[0.6, 0.85]'
  scene.desk.thickness: '0.04'
  scene.object.friction: '0.5'
  scene.object.gray: '1.0'
  scene.object.height: '0.08'
  scene.object.mass: '0.15'
  scene.object.pos: '[0.54, -0.12]'
  scene.object.radius: '0.04'
  scene.physics.cone: elliptic
  scene.physics.integrator: implicitfast
  scene.physics.timestep: '0.002'
  split.heldout_fraction: '0.1'
  threads: '1'
  tool.gray: '0.0'
  tool.height: '0.04'
  tool.mass: '0.1'
  tool.name: T
  tool.segments: '[{''length'': 0.14, ''width'': 0.042, ''x'': 0.0, ''y'': 0.0, ''angle'': 0.0}, {''length'': 0.16, ''width'':
    0.042, ''x'': 0.14, ''y'': -0.08, ''angle'': 90.0}]'
  tool.thickness: '0.03'
  tracking.artifact_location: None
  tracking.contact_sheet_sequences: '8'
  tracking.experiment: tba
  tracking.record_sequences: '4'
  tracking.uri: sqlite:mlflow.db
per_run:
  fig10_12 dnn seed 0 (6354998e628943779b4d5b106de9b0c0):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: dnn
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: features
  fig10_12 dnn seed 1 (bce1bf1b3af047efbb63ac5438054156):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: dnn
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: features
  fig10_12 dnn seed 2 (a5fb0443d1f549f7a056c4cf81f10675):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: dnn
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: features
  fig10_12 som seed 0 (1b25564efc5c46e9ba4eff5bc8553256):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: som
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: features
  fig10_12 som seed 1 (356d66f96f6e4f16a737efe75580f622):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: som
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: features
  fig10_12 som seed 2 (aad88ed7c360437c83caa0bb40685f99):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: som
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: features
  fig13 dnn seed 0 (576e919cb79348f4b15d97dcc2f29c7d):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig13
    features.kind: dnn
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: tools
  fig13 dnn seed 1 (260cae97ca244ee88b9e9185b139e3dd):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig13
    features.kind: dnn
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: tools
  fig13 dnn seed 2 (a184bd73817b4c2c87b3fa01edaecbc1):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig13
    features.kind: dnn
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: tools
  fig14 dnn seed 0 (0411269e6b45456397018f3fc1a1fa5a):
    babble.select: contact
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig14
    features.kind: dnn
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: tools
  fig14 dnn seed 1 (4fd512854f5b45a0a4ec5b4125d48ec6):
    babble.select: contact
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig14
    features.kind: dnn
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: tools
  fig14 dnn seed 2 (3f2c2b806ed94a5e96a781475443f8fa):
    babble.select: contact
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig14
    features.kind: dnn
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: tools
  fig15_16 dnn seed 0 (411ff090770e4ede8e04a1852d2563e2):
    babble.select: contact
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig15_16
    features.kind: dnn
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: tools
  fig15_16 dnn seed 1 (58f332fea98841d395cb92f705208b3a):
    babble.select: contact
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig15_16
    features.kind: dnn
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: tools
  fig15_16 dnn seed 2 (0fb11f09e6d444a09c01399b6fa02ccc):
    babble.select: contact
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig15_16
    features.kind: dnn
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: tools
  fig17 dnn seed 0 (5d3d6d029a5046d498fcef2782dd730b):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: dnn
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig17 dnn seed 1 (6749554e7dae439db48161598af1aa85):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: dnn
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig17 dnn seed 2 (cfad903f920940fcbca8edeb02964268):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: dnn
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: evaluate
  fig17 som seed 0 (b7f240531f9c4d4b869438ede03a3a5a):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: som
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig17 som seed 1 (f25026bbf4aa497fa94b7ef8306eda78):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: som
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig17 som seed 2 (42bf2440a7874738a86438cf6e534bd0):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: som
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: evaluate
  fig18_22 dnn seed 0 (44c34ad79fa643d09fec78da9bde4e05):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.18]'
    eval.object_spread: '[0.0, 0.0]'
    eval.tools: '[''T'', ''L'', ''Y'']'
    experiment_name: fig18_22
    features.kind: dnn
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''T'', ''L'', ''Y'']'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig18_22 dnn seed 1 (2561a0323eef4d4ab834b1b4a1bfe020):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.18]'
    eval.object_spread: '[0.0, 0.0]'
    eval.tools: '[''T'', ''L'', ''Y'']'
    experiment_name: fig18_22
    features.kind: dnn
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''T'', ''L'', ''Y'']'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig18_22 dnn seed 2 (038d7240cae245ce8e70ee49bd592a1f):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.18]'
    eval.object_spread: '[0.0, 0.0]'
    eval.tools: '[''T'', ''L'', ''Y'']'
    experiment_name: fig18_22
    features.kind: dnn
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''T'', ''L'', ''Y'']'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: evaluate
  fig23 dnn seed 0 (dd16235fda394ee585856d1cbc80e4fe):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig23
    features.kind: dnn
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig23 dnn seed 1 (5bd5b64fa5aa4c9f8fc02ec49c66f820):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig23
    features.kind: dnn
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig23 dnn seed 2 (f1bfdc22533f496a90ebdf5b1bbcf38a):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig23
    features.kind: dnn
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: evaluate
