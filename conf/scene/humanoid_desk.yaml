# Humanoid upper body at a desk (docs/method.md, "Babbling"). Link sizes follow an adult human
# (ACTROID-like; assumed). The arm plane is 0.13 m above the desk so the links pass over
# the 0.08 m object; the hand hangs down to 3 cm above the desk.
arm:
  shoulder: [0.0, -0.20, 0.13]
  upper_arm_length: 0.28
  forearm_length: 0.24
  hand_length: 0.08
  hand_width: 0.07
  hand_drop: 0.10
  upper_arm_radius: 0.035
  forearm_radius: 0.03
  link_mass: [2.0, 1.2, 0.4]
  gray: 0.8  # bright links and hand on a mid-gray desk; tools are black, the object white
  hand_gray: 0.85
  damping: 0.5
  armature: 0.02
  # Seven DOFs with human ranges of motion (assumed values, radians, measured from the
  # arm held forward, palm facing inward). Three move in the desk plane; four are held.
  joints:
    - {name: shoulder_yaw, body: upper_arm, axis: [0, 0, 1], range: [-1.57, 0.70], moving: true, kp: 400, kv: 20}
    - {name: shoulder_pitch, body: upper_arm, axis: [0, -1, 0], range: [-1.0, 1.5], fixed: 0.0}
    - {name: shoulder_roll, body: upper_arm, axis: [1, 0, 0], range: [-1.2, 1.2], fixed: 0.0}
    - {name: elbow, body: forearm, axis: [0, 0, 1], range: [0.0, 2.4], moving: true, kp: 400, kv: 20}
    - {name: forearm_roll, body: forearm, axis: [1, 0, 0], range: [-1.4, 1.4], fixed: 0.0}
    - {name: wrist_yaw, body: hand, axis: [0, 0, 1], range: [-1.2, 1.2], moving: true, kp: 200, kv: 10}
    - {name: wrist_pitch, body: hand, axis: [0, -1, 0], range: [-0.4, 0.6], fixed: 0.0}
# The head camera looks down on the desk from above (a head leaning over it: a camera
# behind the hand would lose the tool under it) and frames the region the hand and tools
# reach (x 0.25..0.75 m, y -0.57..0.28 m, the tools at both initial poses included): 2.75 cm
# per pixel everywhere, so a 4.2 cm tool is 1.5 px wide.
camera:
  pos: [0.42, -0.145, 1.0]
  target: [0.5, -0.145, 0.0]
  fovy: 36
  width: 32
  height: 24
  supersample: 4
# the centre of the object's starting region (babble.object_spread around it)
object:
  pos: [0.54, -0.12]
  radius: 0.04
  height: 0.08
  mass: 0.15
  friction: 0.5
  gray: 1.0
desk:
  center: [0.45, -0.10]
  half_size: [0.60, 0.85]
  thickness: 0.04
  floor_z: -0.75
  gray: 0.4
physics:
  timestep: 0.002
  integrator: implicitfast
  cone: elliptic
