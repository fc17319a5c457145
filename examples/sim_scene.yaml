# A scene for `partgrasp simulate --config examples/sim_scene.yaml ...`: every field is
# optional and defaults to the values shown in partgrasp_drake/systems/scene.py (SceneConfig).
# Lengths in metres, angles in degrees, times in seconds. `--object` and `--object-pose`
# on the command line override the object section.
plant:
  time_step: 0.002                 # 5 ms drops grasps; 10 ms fails most side grasps
  contact_model: point
  discrete_contact_approximation: sap
object:
  model: package://partgrasp_drake/objects/poc/cylinder_medium.sdf
  x: 0.0
  y: 0.0
  yaw_deg: 0.0
  rest_rpy_deg: [0, 0, 0]
wsg:
  force_limit: 40.0                # N
sequencer:
  latch_time: 0.1
  safe_height: 0.40
  lift_height: 0.15
  durations: {to_safe_height: 0.8, to_pregrasp: 0.5, approach: 0.5, close: 0.4, lift: 0.6,
              hold: 1.0}
cameras:                           # two cameras, fused into one cloud
  - name: front
    eye: [0.45, 0.0, 0.45]
    target: [0.0, 0.0, 0.05]
    noise: {sigma: 0.001, dropout: 0.02, seed: 0}
  - name: left
    eye: [0.0, 0.45, 0.45]
    target: [0.0, 0.0, 0.05]
    width: 320
    height: 240
perception:
  crop_min: [-0.3, -0.3, 0.005]
  crop_max: [0.3, 0.3, 0.40]
  voxel_size: 0.0
  snapshot_time: 0.05
