# Objects at the edges of the arm's reach, for
#   partgrasp evaluate --objects examples/reach/objects.yaml --robot arm
# The arm (SceneConfig.arm, models/arm/iiwa14_style.sdf) stands beside the table's -y edge,
# its base at (0, -0.62) m facing +y; its shoulder (axis 2) is 0.36 m above the table and
# its wrist point reaches 0.82 m from it (the iiwa 14's data sheet), and no closer than
# about 0.41 m (axis 4 bends at most 120 deg). G is 0.248 m beyond the wrist point.
# `place` is x, y (m) and yaw (deg) in W; the evaluation adds its ±4 cm and ±15 deg.
#
# limit   (y = +0.14 to +0.18, 0.76-0.80 m from the base): near the reach limit: grasps
#         from above reach, grasps from the far side (wrist beyond the object) do not.
# behind  (the table centre, handles along +y, away from the base): the handle the parts
#         predict is behind the object as seen from the base; reaching it from the far
#         side is out of reach, from above it is at the limit.
# near    (y = -0.18 to -0.22, 0.40-0.44 m from the base): close to the base: side grasps
#         from the base's side fold the elbow past its limit; from above and from the far
#         side they reach.
# Models: the novel set's (models/objects/novel/) and the training library's
# (models/objects/library/), at their resting orientations.
objects:
  - {name: thermos_limit, model: package://partgrasp_drake/objects/novel/thermos.sdf,
     group: limit, place: [0.0, 0.16, 0]}
  - {name: wine_bottle_limit, model: package://partgrasp_drake/objects/novel/wine_bottle.sdf,
     group: limit, place: [0.10, 0.14, 0]}
  - {name: tumbler_limit, model: package://partgrasp_drake/objects/novel/tumbler.sdf,
     group: limit, place: [-0.10, 0.15, 0]}
  - {name: spice_jar_limit, model: package://partgrasp_drake/objects/novel/spice_jar.sdf,
     group: limit, place: [0.0, 0.18, 0]}
  - {name: can_limit, model: package://partgrasp_drake/objects/library/can_00.sdf,
     group: limit, place: [0.05, 0.17, 0]}
  - {name: saucepan_behind, model: package://partgrasp_drake/objects/novel/saucepan.sdf,
     group: behind, place: [0.0, 0.0, 90]}
  - {name: frying_pan_behind, model: package://partgrasp_drake/objects/novel/frying_pan.sdf,
     group: behind, place: [0.0, -0.05, 90]}
  - {name: pitcher_behind, model: package://partgrasp_drake/objects/novel/pitcher.sdf,
     group: behind, place: [0.0, 0.0, 90]}
  - {name: mug_behind, model: package://partgrasp_drake/objects/library/mug_00.sdf,
     group: behind, place: [0.0, 0.05, 90]}
  - {name: pan_behind, model: package://partgrasp_drake/objects/library/pan_00.sdf,
     group: behind, place: [0.0, -0.05, 90]}
  - {name: pepper_grinder_near, model: package://partgrasp_drake/objects/novel/pepper_grinder.sdf,
     group: near, place: [0.0, -0.20, 0]}
  - {name: gable_carton_near, model: package://partgrasp_drake/objects/novel/gable_carton.sdf,
     group: near, place: [0.08, -0.18, 0]}
  - {name: soap_bottle_near, model: package://partgrasp_drake/objects/novel/soap_bottle.sdf,
     group: near, place: [-0.08, -0.20, 0]}
  - {name: box_near, model: package://partgrasp_drake/objects/library/box_00.sdf,
     group: near, place: [0.0, -0.22, 0]}
  - {name: jar_near, model: package://partgrasp_drake/objects/library/jar_00.sdf,
     group: near, place: [0.05, -0.19, 0]}
