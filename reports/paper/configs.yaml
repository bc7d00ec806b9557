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
  eval.example_goals: '3'
  eval.goals_per_tool: '100'
  eval.headline_radii: '[2.0, 4.0]'
  eval.initial_poses: '[]'
  eval.methods: '[''plan'', ''none'', ''shoot'', ''shoot10x'', ''nearest'', ''oracle'', ''replay'']'
  eval.min_displacement_px: '2.0'
  eval.oracle_candidates: '32'
  eval.oracle_goals_per_tool: '20'
  eval.outcome_candidates: '256'
  eval.outcome_trees: '300'
  eval.radii: '[0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0]'
  features.adam.batch: '128'
  features.adam.epochs: '130'
  features.adam.lr: '0.001'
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
  features.spatial.sigma_px: '1.3'
  features.time_budget_s: '0.0'
  features.tools: '[''bare'', ''I'', ''T'']'
  goal_image: None
  mtrnn.body_batch: '0'
  mtrnn.body_epochs: '20000'
  mtrnn.body_motions: own
  mtrnn.body_select: all
  mtrnn.body_sequences: None
  mtrnn.cs0_penalty: '0.0'
  mtrnn.fast: '60'
  mtrnn.feedback: '0.5'
  mtrnn.feedback_features: '1.0'
  mtrnn.joint_weight: '8.0'
  mtrnn.lr: '0.003'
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
  mtrnn.tau_fast: '1.0'
  mtrnn.tau_io: '1.0'
  mtrnn.tau_slow: '70.0'
  mtrnn.tools_body: frozen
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
  fig10_12 dnn seed 0 (8730ae5b5b78420c8afdaa54a9ccd15e):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: dnn
    features.seed: '0'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: features
  fig10_12 dnn seed 1 (0e6817a66bef4a038a0ad3a3a0595fb1):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: dnn
    features.seed: '1'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: features
  fig10_12 dnn seed 2 (57ac209b4572434783403fbf445f1819):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: dnn
    features.seed: '2'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: features
  fig10_12 som seed 0 (6ccbaea8aad84f1f8657f10da340e353):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: som
    features.seed: '0'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: features
  fig10_12 som seed 1 (20e208d1bbd84121b1b23d2b401014e8):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: som
    features.seed: '1'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: features
  fig10_12 som seed 2 (2df0bfba526a420ea7f4b87912862567):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig10_12
    features.kind: som
    features.seed: '2'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: features
  fig13 dnn seed 0 (b62739ee28ef4cbf9ccd53835008ef02):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig13
    features.kind: dnn
    features.seed: '0'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: tools
  fig13 dnn seed 1 (7c1e3b444bc94459ac052da404ab2c17):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig13
    features.kind: dnn
    features.seed: '1'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: tools
  fig13 dnn seed 2 (183fbf80e5f04d53b438651bf720a011):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig13
    features.kind: dnn
    features.seed: '2'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: tools
  fig14 dnn seed 0 (b04f5bc24ff9419f8d21cabb945794fd):
    babble.select: contact
    eval.goal_seed: '1000003'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig14
    features.kind: dnn
    features.seed: '0'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: tools
  fig14 dnn seed 1 (1ee7af465016449eaed019b968a77dfa):
    babble.select: contact
    eval.goal_seed: '1000004'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig14
    features.kind: dnn
    features.seed: '1'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: tools
  fig14 dnn seed 2 (d12ad67302b74d1dbc2e453b18ef2120):
    babble.select: contact
    eval.goal_seed: '1000005'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig14
    features.kind: dnn
    features.seed: '2'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: tools
  fig15_16 dnn seed 0 (340e14e668c04d48bd99dc1a1b4ec235):
    babble.select: contact
    eval.goal_seed: '1000003'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig15_16
    features.kind: dnn
    features.seed: '0'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: tools
  fig15_16 dnn seed 1 (4423f312c19949968551a7c4ba4d57a6):
    babble.select: contact
    eval.goal_seed: '1000004'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig15_16
    features.kind: dnn
    features.seed: '1'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: tools
  fig15_16 dnn seed 2 (7cd23ce7867d408798d4c568a0fc47d5):
    babble.select: contact
    eval.goal_seed: '1000005'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig15_16
    features.kind: dnn
    features.seed: '2'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: tools
  fig17 dnn seed 0 (ec36390d9d5041a6bf97222c132f7988):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: dnn
    features.seed: '0'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig17 dnn seed 1 (d1205595c9df40868bbb07854097f0d4):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: dnn
    features.seed: '1'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig17 dnn seed 2 (8bb451fbb6b346f78d3d7218199a1f92):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: dnn
    features.seed: '2'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: evaluate
  fig17 som seed 0 (bc33b15bcba24027a19c048a6abb5684):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: som
    features.seed: '0'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig17 som seed 1 (059da8ea27c844cc9b98b88f956438ce):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: som
    features.seed: '1'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig17 som seed 2 (09c51bbe3db94f6bb0002b00f732b336):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig17
    features.kind: som
    features.seed: '2'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: evaluate
  fig18_22 dnn seed 0 (4d3755b5edce4835a609f09552e382be):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.object_offset: '[0.0, 0.18]'
    eval.object_spread: '[0.0, 0.0]'
    eval.tools: '[''T'', ''L'', ''Y'']'
    experiment_name: fig18_22
    features.kind: dnn
    features.seed: '0'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig18_22 dnn seed 1 (38729529cde1430e91fa3ba0e719f089):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.object_offset: '[0.0, 0.18]'
    eval.object_spread: '[0.0, 0.0]'
    eval.tools: '[''T'', ''L'', ''Y'']'
    experiment_name: fig18_22
    features.kind: dnn
    features.seed: '1'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig18_22 dnn seed 2 (f91bb4a05f93495b9ed5ac3490461313):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.object_offset: '[0.0, 0.18]'
    eval.object_spread: '[0.0, 0.0]'
    eval.tools: '[''T'', ''L'', ''Y'']'
    experiment_name: fig18_22
    features.kind: dnn
    features.seed: '2'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: evaluate
  fig23 dnn seed 0 (355cd5b41295405193b49e464b336038):
    babble.select: all
    eval.goal_seed: '1000003'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig23
    features.kind: dnn
    features.seed: '0'
    mtrnn.seed: '0'
    seed: '0'
    split.seed: '0'
    stage: evaluate
  fig23 dnn seed 1 (63c154b10e5f489d9b148d6c4cd6af59):
    babble.select: all
    eval.goal_seed: '1000004'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig23
    features.kind: dnn
    features.seed: '1'
    mtrnn.seed: '1'
    seed: '1'
    split.seed: '1'
    stage: evaluate
  fig23 dnn seed 2 (63a673697cb54d69b3015be2e507b056):
    babble.select: all
    eval.goal_seed: '1000005'
    eval.object_offset: '[0.0, 0.0]'
    eval.object_spread: None
    eval.tools: '[''bare'', ''I'', ''T'', ''L'', ''J'', ''Y'', ''C'']'
    experiment_name: fig23
    features.kind: dnn
    features.seed: '2'
    mtrnn.seed: '2'
    seed: '2'
    split.seed: '2'
    stage: evaluate
