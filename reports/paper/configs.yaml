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
  mtrnn.cs0_encoder: 'False'
  mtrnn.cs0_penalty: '0.0'
  mtrnn.fast: '60'
  mtrnn.feedback_features: '1.0'
  mtrnn.input_noise: '0.0'
  mtrnn.lr: '0.003'
  mtrnn.object_weight: '0.0'
  mtrnn.pb: '5'
  mtrnn.pb_epochs: '2000'
  mtrnn.pb_lr: '0.01'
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
  mtrnn.tools_cs0: shared
  mtrnn.validation_fraction: '0.1'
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
  report.allow_mixed_commits: 'False'
  report.commit: None
  report.experiments: '[''fig10_12'', ''fig13'', ''fig14'', ''fig15_16'', ''fig17'', ''fig17_best'', ''fig18_22'', ''fig23'']'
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
  fig10_12 dnn seed 0 (1b3c9125e198439b97656bd782135a24):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: dnn
    features.n_features: '25'
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '0'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '0'
    split.seed: '0'
    stage: features
  fig10_12 dnn seed 1 (dbafc2720d2a4deeb4c8f63d0b49a604):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: dnn
    features.n_features: '25'
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '1'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '1'
    split.seed: '1'
    stage: features
  fig10_12 dnn seed 2 (d5fc1b4fc19f486d90378bd46fc1c86b):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: dnn
    features.n_features: '25'
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '2'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '2'
    split.seed: '2'
    stage: features
  fig10_12 som seed 0 (1c73fa0449f74595860c4722e646d238):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: som
    features.n_features: '25'
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '0'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '0'
    split.seed: '0'
    stage: features
  fig10_12 som seed 1 (566e46aa31d5460eb4f57d8f9d0991bc):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: som
    features.n_features: '25'
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '1'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '1'
    split.seed: '1'
    stage: features
  fig10_12 som seed 2 (479ff2ccdf4441e4849d03e227ee4e5b):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: som
    features.n_features: '25'
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '2'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '2'
    split.seed: '2'
    stage: features
  fig13 dnn seed 0 (637ffd69597f4ec888ddca43e97f1cd5):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig13
    features.kind: dnn
    features.n_features: '25'
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '0'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '0'
    split.seed: '0'
    stage: tools
  fig13 dnn seed 1 (986aab22e0d943218fb47736bf49237b):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig13
    features.kind: dnn
    features.n_features: '25'
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '1'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '1'
    split.seed: '1'
    stage: tools
  fig13 dnn seed 2 (fcf3002345fd4ef1b5925b9cd1eea68b):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig13
    features.kind: dnn
    features.n_features: '25'
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '2'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '2'
    split.seed: '2'
    stage: tools
  fig14 dnn seed 0 (0a3b99c837df4fdb8bed22704cb73b0a):
    babble.select: contact
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig14
    features.kind: dnn
    features.n_features: '25'
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '0'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '0'
    split.seed: '0'
    stage: tools
  fig14 dnn seed 1 (3358969c35fc47c7ae2fc3b23db764a8):
    babble.select: contact
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig14
    features.kind: dnn
    features.n_features: '25'
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '1'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '1'
    split.seed: '1'
    stage: tools
  fig14 dnn seed 2 (294daba1153f4a82ae2d253435a48d13):
    babble.select: contact
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig14
    features.kind: dnn
    features.n_features: '25'
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '2'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '2'
    split.seed: '2'
    stage: tools
  fig15_16 dnn seed 0 (286684918ed24c42925738e67e259981):
    babble.select: contact
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig15_16
    features.kind: dnn
    features.n_features: '25'
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '0'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '0'
    split.seed: '0'
    stage: tools
  fig15_16 dnn seed 1 (504efb1586ff4ef99b6f7d1061ed215f):
    babble.select: contact
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig15_16
    features.kind: dnn
    features.n_features: '25'
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '1'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '1'
    split.seed: '1'
    stage: tools
  fig15_16 dnn seed 2 (c27a84a171314282a05702115d94604f):
    babble.select: contact
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig15_16
    features.kind: dnn
    features.n_features: '25'
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '2'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '2'
    split.seed: '2'
    stage: tools
  fig17 dnn seed 0 (1bf86a8f3e3a4f19aa7a11c0af11cf1c):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: dnn
    features.n_features: '25'
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '0'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig17 dnn seed 1 (ad1bee2b7d864cf396efe68aef386714):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: dnn
    features.n_features: '25'
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '1'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig17 dnn seed 2 (cd0ca9a54851468c96ec6d44822113a1):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: dnn
    features.n_features: '25'
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '2'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '2'
    split.seed: '2'
    stage: evaluate
  fig17 som seed 0 (7e5931ccabf0464395a87b0e6c40a896):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: som
    features.n_features: '25'
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '0'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig17 som seed 1 (24c254276dd2446da307be0bbf53d110):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: som
    features.n_features: '25'
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '1'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig17 som seed 2 (ec811f5a67a04228b8750740a30997bf):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: som
    features.n_features: '25'
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '2'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '2'
    split.seed: '2'
    stage: evaluate
  fig17_best spatial seed 0 (147c68d66bf043809310bd4c9037c66a):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''nearest'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17_best
    features.kind: spatial
    features.n_features: '24'
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: gru
    mtrnn.displacement: 'True'
    mtrnn.feedback: '0.0'
    mtrnn.joint_weight: '0.01'
    mtrnn.pb_per: tool
    mtrnn.seed: '0'
    mtrnn.tools_body: tuned
    mtrnn.zero_cs0: 'True'
    plan.space: motion
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig17_best spatial seed 1 (7b60ec85bc5e42f2bc7753f2b977f77f):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''nearest'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17_best
    features.kind: spatial
    features.n_features: '24'
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: gru
    mtrnn.displacement: 'True'
    mtrnn.feedback: '0.0'
    mtrnn.joint_weight: '0.01'
    mtrnn.pb_per: tool
    mtrnn.seed: '1'
    mtrnn.tools_body: tuned
    mtrnn.zero_cs0: 'True'
    plan.space: motion
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig17_best spatial seed 2 (44af62d6371a47a3a20b0f6f5d9ff7c4):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''nearest'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17_best
    features.kind: spatial
    features.n_features: '24'
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: gru
    mtrnn.displacement: 'True'
    mtrnn.feedback: '0.0'
    mtrnn.joint_weight: '0.01'
    mtrnn.pb_per: tool
    mtrnn.seed: '2'
    mtrnn.tools_body: tuned
    mtrnn.zero_cs0: 'True'
    plan.space: motion
    seed: '2'
    split.seed: '2'
    stage: evaluate
  fig18_22 dnn seed 0 (cd0276c2d32046e1a01021683d35f638):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.18]'
    eval.object_spread: '[0.0, 0.0]'
    eval.tools: '[''T'', ''L'', ''Y'']'
    experiment_name: fig18_22
    features.kind: dnn
    features.n_features: '25'
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''T'', ''L'', ''Y'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '0'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig18_22 dnn seed 1 (6d8aae04872d4f0e920912b00fdc3afb):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.18]'
    eval.object_spread: '[0.0, 0.0]'
    eval.tools: '[''T'', ''L'', ''Y'']'
    experiment_name: fig18_22
    features.kind: dnn
    features.n_features: '25'
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''T'', ''L'', ''Y'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '1'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig18_22 dnn seed 2 (eeaabdbab5c64ddc923f9dcefb578e87):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'']'
    eval.object_offset: '[0.0, 0.18]'
    eval.object_spread: '[0.0, 0.0]'
    eval.tools: '[''T'', ''L'', ''Y'']'
    experiment_name: fig18_22
    features.kind: dnn
    features.n_features: '25'
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''T'', ''L'', ''Y'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '2'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '2'
    split.seed: '2'
    stage: evaluate
  fig23 dnn seed 0 (4c2b005de7e74db58d7f523e5e00ece3):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig23
    features.kind: dnn
    features.n_features: '25'
    features.seed: '0'
    ladder.seed: '0'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '0'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig23 dnn seed 1 (d8178414f6634db3a904b0c4e5a206dc):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig23
    features.kind: dnn
    features.n_features: '25'
    features.seed: '1'
    ladder.seed: '1'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '1'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig23 dnn seed 2 (094c36d0c73b49779e39b1f38a5bf5ca):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'', ''outcome_gp'', ''replan'']'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig23
    features.kind: dnn
    features.n_features: '25'
    features.seed: '2'
    ladder.seed: '2'
    ladder.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    mtrnn.cell: mtrnn
    mtrnn.displacement: 'False'
    mtrnn.feedback: '0.5'
    mtrnn.joint_weight: '8.0'
    mtrnn.pb_per: sequence
    mtrnn.seed: '2'
    mtrnn.tools_body: frozen
    mtrnn.zero_cs0: 'False'
    plan.space: cs0
    seed: '2'
    split.seed: '2'
    stage: evaluate
