# A scene for `partgrasp simulate --config examples/sim_scene.yaml ...`: every field is
# optional and defaults to the values of SceneConfig (partgrasp_drake/systems/scene_config.py).
# Loaded with pydrake.common.yaml.yaml_load_typed: `plant` is a Drake MultibodyPlantConfig
# and each camera a Drake CameraConfig. Lengths in metres, angles in degrees, times in
# seconds. `--object` and `--object-pose` on the command line override the object section.
plant:
  time_step: 0.002                 # 5 ms drops grasps; 10 ms fails most side grasps
  contact_model: point
  discrete_contact_approximation: sap   # or similar/lagged: TAMSI ignores the gantry's gains
  use_sampled_output_ports: false  # outputs from the current state: a discrete step, ~10 % faster
table:
  model: package://partgrasp_drake/scene/table.sdf   # static; top surface at z = 0 of M
  top_z: 0.0                       # world height of the table top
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
  durations: {to_safe_height: 0.45, to_pregrasp: 0.5, approach: 0.5, close: 0.4, lift: 0.6,
              hold: 1.0}
cameras:                           # two depth cameras, fused into one cloud
  - name: front                    # at (0.45, 0, 0.45) looking at (0, 0, 0.05)
    width: 640
    height: 480
    focal: !FovDegrees {y: 45}     # without the tag, focal is a FocalLength (pixels)
    clipping_near: 0.05
    clipping_far: 3.0
    z_near: 0.1                    # the depth range
    z_far: 2.0
    X_PB:
      translation: [0.45, 0.0, 0.45]
      rotation: !Rpy {deg: [-131.63353934, 0.0, 90.0]}
    rgb: false
    depth: true
  - name: left                     # at (0, 0.45, 0.45) looking at (0, 0, 0.05)
    width: 320
    height: 240
    focal: !FovDegrees {y: 45}
    clipping_near: 0.05
    clipping_far: 3.0
    z_near: 0.1
    z_far: 2.0
    X_PB:
      translation: [0.0, 0.45, 0.45]
      rotation: !Rpy {deg: [-131.63353934, 0.0, -180.0]}
    rgb: false
    depth: true
depth_noise:                       # per camera name; cameras not listed are noise-free
  front: {sigma: 0.001, dropout: 0.02, seed: 0}
perception:
  crop_min: [-0.3, -0.3, 0.005]
  crop_max: [0.3, 0.3, 0.40]
  voxel_size: 0.0
  snapshot_time: 0.05
