# Validated by `partgrasp validate-demos examples/library/demos_raw.yaml --trials 1 --seed 0`: 414 of 442 grasps kept.
objects:
  can_00: {model: 'package://partgrasp_drake/objects/library/can_00.sdf'}
  can_01: {model: 'package://partgrasp_drake/objects/library/can_01.sdf'}
  can_02: {model: 'package://partgrasp_drake/objects/library/can_02.sdf'}
  can_03: {model: 'package://partgrasp_drake/objects/library/can_03.sdf'}
  can_04: {model: 'package://partgrasp_drake/objects/library/can_04.sdf'}
  can_06: {model: 'package://partgrasp_drake/objects/library/can_06.sdf'}
  bottle_00: {model: 'package://partgrasp_drake/objects/library/bottle_00.sdf'}
  bottle_01: {model: 'package://partgrasp_drake/objects/library/bottle_01.sdf'}
  bottle_02: {model: 'package://partgrasp_drake/objects/library/bottle_02.sdf'}
  bottle_03: {model: 'package://partgrasp_drake/objects/library/bottle_03.sdf'}
  bottle_04: {model: 'package://partgrasp_drake/objects/library/bottle_04.sdf'}
  bottle_05: {model: 'package://partgrasp_drake/objects/library/bottle_05.sdf'}
  bottle_06: {model: 'package://partgrasp_drake/objects/library/bottle_06.sdf'}
  bottle_07: {model: 'package://partgrasp_drake/objects/library/bottle_07.sdf'}
  jar_00: {model: 'package://partgrasp_drake/objects/library/jar_00.sdf'}
  jar_01: {model: 'package://partgrasp_drake/objects/library/jar_01.sdf'}
  jar_02: {model: 'package://partgrasp_drake/objects/library/jar_02.sdf'}
  jar_03: {model: 'package://partgrasp_drake/objects/library/jar_03.sdf'}
  jar_04: {model: 'package://partgrasp_drake/objects/library/jar_04.sdf'}
  jar_05: {model: 'package://partgrasp_drake/objects/library/jar_05.sdf'}
  jar_06: {model: 'package://partgrasp_drake/objects/library/jar_06.sdf'}
  box_00: {model: 'package://partgrasp_drake/objects/library/box_00.sdf'}
  box_01: {model: 'package://partgrasp_drake/objects/library/box_01.sdf'}
  box_02: {model: 'package://partgrasp_drake/objects/library/box_02.sdf'}
  box_03: {model: 'package://partgrasp_drake/objects/library/box_03.sdf'}
  box_04: {model: 'package://partgrasp_drake/objects/library/box_04.sdf'}
  box_05: {model: 'package://partgrasp_drake/objects/library/box_05.sdf'}
  box_06: {model: 'package://partgrasp_drake/objects/library/box_06.sdf'}
  box_07: {model: 'package://partgrasp_drake/objects/library/box_07.sdf'}
  box_08: {model: 'package://partgrasp_drake/objects/library/box_08.sdf'}
  box_09: {model: 'package://partgrasp_drake/objects/library/box_09.sdf'}
  box_10: {model: 'package://partgrasp_drake/objects/library/box_10.sdf'}
  box_11: {model: 'package://partgrasp_drake/objects/library/box_11.sdf'}
  mug_00: {model: 'package://partgrasp_drake/objects/library/mug_00.sdf'}
  mug_01: {model: 'package://partgrasp_drake/objects/library/mug_01.sdf'}
  mug_02: {model: 'package://partgrasp_drake/objects/library/mug_02.sdf'}
  mug_03: {model: 'package://partgrasp_drake/objects/library/mug_03.sdf'}
  mug_04: {model: 'package://partgrasp_drake/objects/library/mug_04.sdf'}
  mug_05: {model: 'package://partgrasp_drake/objects/library/mug_05.sdf'}
  mug_06: {model: 'package://partgrasp_drake/objects/library/mug_06.sdf'}
  jug_00: {model: 'package://partgrasp_drake/objects/library/jug_00.sdf'}
  jug_01: {model: 'package://partgrasp_drake/objects/library/jug_01.sdf'}
  jug_02: {model: 'package://partgrasp_drake/objects/library/jug_02.sdf'}
  jug_03: {model: 'package://partgrasp_drake/objects/library/jug_03.sdf'}
  jug_04: {model: 'package://partgrasp_drake/objects/library/jug_04.sdf'}
  jug_05: {model: 'package://partgrasp_drake/objects/library/jug_05.sdf'}
  pot_00: {model: 'package://partgrasp_drake/objects/library/pot_00.sdf'}
  pot_01: {model: 'package://partgrasp_drake/objects/library/pot_01.sdf'}
  pot_04: {model: 'package://partgrasp_drake/objects/library/pot_04.sdf'}
  pot_05: {model: 'package://partgrasp_drake/objects/library/pot_05.sdf'}
  pan_00: {model: 'package://partgrasp_drake/objects/library/pan_00.sdf'}
  pan_01: {model: 'package://partgrasp_drake/objects/library/pan_01.sdf'}
  pan_02: {model: 'package://partgrasp_drake/objects/library/pan_02.sdf'}
  pan_03: {model: 'package://partgrasp_drake/objects/library/pan_03.sdf'}
  pan_04: {model: 'package://partgrasp_drake/objects/library/pan_04.sdf'}
  pan_05: {model: 'package://partgrasp_drake/objects/library/pan_05.sdf'}
  hammer_00: {model: 'package://partgrasp_drake/objects/library/hammer_00.sdf'}
  hammer_01: {model: 'package://partgrasp_drake/objects/library/hammer_01.sdf'}
  hammer_02: {model: 'package://partgrasp_drake/objects/library/hammer_02.sdf'}
  hammer_03: {model: 'package://partgrasp_drake/objects/library/hammer_03.sdf'}
  hammer_04: {model: 'package://partgrasp_drake/objects/library/hammer_04.sdf'}
  hammer_05: {model: 'package://partgrasp_drake/objects/library/hammer_05.sdf'}
  tool_00: {model: 'package://partgrasp_drake/objects/library/tool_00.sdf'}
  tool_01: {model: 'package://partgrasp_drake/objects/library/tool_01.sdf'}
  tool_02: {model: 'package://partgrasp_drake/objects/library/tool_02.sdf'}
  tool_03: {model: 'package://partgrasp_drake/objects/library/tool_03.sdf'}
  tool_04: {model: 'package://partgrasp_drake/objects/library/tool_04.sdf'}
  tool_05: {model: 'package://partgrasp_drake/objects/library/tool_05.sdf'}
  pebble_00: {model: 'package://partgrasp_drake/objects/library/pebble_00.sdf'}
  pebble_01: {model: 'package://partgrasp_drake/objects/library/pebble_01.sdf'}
  pebble_02: {model: 'package://partgrasp_drake/objects/library/pebble_02.sdf'}
  pebble_03: {model: 'package://partgrasp_drake/objects/library/pebble_03.sdf'}
  pebble_04: {model: 'package://partgrasp_drake/objects/library/pebble_04.sdf'}
  pebble_05: {model: 'package://partgrasp_drake/objects/library/pebble_05.sdf'}
  pebble_06: {model: 'package://partgrasp_drake/objects/library/pebble_06.sdf'}
  pebble_07: {model: 'package://partgrasp_drake/objects/library/pebble_07.sdf'}
grasps:
- object: can_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.04]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.088
- object: can_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.04]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.088
- object: can_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.088
- object: can_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.088
- object: can_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.05]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.088
- object: can_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.05]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.088
- object: can_00
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.08]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.088
- object: can_00
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.08]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.088
- object: can_00
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.09]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.088
- object: can_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.034]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.082
- object: can_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.034]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.082
- object: can_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.082
- object: can_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.082
- object: can_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0425]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.082
- object: can_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0425]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.082
- object: can_01
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.065]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.082
- object: can_01
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.065]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.082
- object: can_01
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.075]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.082
- object: can_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.109
- object: can_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.109
- object: can_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0218]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.109
- object: can_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0218]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.109
- object: can_02
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0235]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.109
- object: can_02
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0235]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.109
- object: can_02
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.0335]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.109
- object: can_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0342]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.094
- object: can_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0342]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.094
- object: can_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.094
- object: can_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.094
- object: can_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0428]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.094
- object: can_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0428]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.094
- object: can_03
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0655]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.094
- object: can_03
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0655]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.094
- object: can_03
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.0755]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.096
- object: can_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.006]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.107
- object: can_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: can_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.107
- object: can_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0205]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: can_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0205]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.107
- object: can_04
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.021]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.107
- object: can_04
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.021]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.107
- object: can_04
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.031]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.107
- object: can_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0314]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.092
- object: can_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0314]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.092
- object: can_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.092
- object: can_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.092
- object: can_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0392]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.092
- object: can_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0392]
    rpy_deg: [90.0, 0.0, 45.0]
  width: 0.092
- object: can_06
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0585]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.092
- object: can_06
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0585]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.092
- object: can_06
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.0685]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.094
- object: bottle_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0908]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0908]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0554]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0554]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0111]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0111]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.103]
    rpy_deg: [90.0, 0.0, -29.999999999999996]
  width: 0.062
- object: bottle_00
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.123]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.066
- object: bottle_00
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.123]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.066
- object: bottle_00
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.128]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.066
- object: bottle_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0838]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0838]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0527]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0527]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.014]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.014]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.087]
    rpy_deg: [90.0, 0.0, -29.999999999999996]
  width: 0.058
- object: bottle_01
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.1105]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.062
- object: bottle_01
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.1105]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.062
- object: bottle_01
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.1155]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.062
- object: bottle_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.061]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.108
- object: bottle_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.061]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.108
- object: bottle_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0433]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.108
- object: bottle_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0433]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.108
- object: bottle_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0141]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.108
- object: bottle_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0141]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.108
- object: bottle_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0665]
    rpy_deg: [90.0, 0.0, -29.999999999999996]
  width: 0.066
- object: bottle_02
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.084]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.07
- object: bottle_02
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.084]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.07
- object: bottle_02
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.089]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.07
- object: bottle_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.098]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.092
- object: bottle_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.098]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.092
- object: bottle_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0584]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.092
- object: bottle_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0584]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.092
- object: bottle_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0089]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.092
- object: bottle_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0089]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.092
- object: bottle_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.1025]
    rpy_deg: [90.0, 0.0, -29.999999999999996]
  width: 0.068
- object: bottle_03
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.1355]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.072
- object: bottle_03
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.1355]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.072
- object: bottle_03
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.1405]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.072
- object: bottle_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.077]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.102
- object: bottle_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.077]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.102
- object: bottle_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0607]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.102
- object: bottle_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0607]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.102
- object: bottle_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0322]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.102
- object: bottle_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0322]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.102
- object: bottle_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0675]
    rpy_deg: [90.0, 0.0, -29.999999999999996]
  width: 0.06
- object: bottle_04
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.1]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.064
- object: bottle_04
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.1]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.064
- object: bottle_04
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.105]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.064
- object: bottle_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0615]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0615]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0484]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0484]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0216]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0216]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0625]
    rpy_deg: [90.0, 0.0, -29.999999999999996]
  width: 0.066
- object: bottle_05
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0845]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.07
- object: bottle_05
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0845]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.07
- object: bottle_05
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.0895]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.07
- object: bottle_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.072]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.105
- object: bottle_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0432]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.105
- object: bottle_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0432]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.105
- object: bottle_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0072]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.105
- object: bottle_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0072]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.105
- object: bottle_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.077]
    rpy_deg: [90.0, 0.0, -29.999999999999996]
  width: 0.064
- object: bottle_06
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.096]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.068
- object: bottle_06
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.096]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.068
- object: bottle_06
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.101]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.068
- object: bottle_07
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0775]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_07
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0775]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_07
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0576]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_07
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0576]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_07
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0271]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.107
- object: bottle_07
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0271]
    rpy_deg: [90.0, 0.0, 29.999999999999996]
  width: 0.107
- object: bottle_07
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0685]
    rpy_deg: [90.0, 0.0, -29.999999999999996]
  width: 0.058
- object: bottle_07
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.1005]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.062
- object: bottle_07
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.1005]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.062
- object: bottle_07
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.1055]
    rpy_deg: [180.0, 0.0, 45.0]
  width: 0.062
- object: jar_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0105]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.1
- object: jar_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0105]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.1
- object: jar_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0052]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.1
- object: jar_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0052]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.1
- object: jar_00
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0305]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.108
- object: jar_00
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0305]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.108
- object: jar_00
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.0375]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.108
- object: jar_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0337]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.106
- object: jar_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0337]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.106
- object: jar_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0008]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.106
- object: jar_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0008]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.106
- object: jar_01
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.045]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.109
- object: jar_01
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.045]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.109
- object: jar_01
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.052]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.109
- object: jar_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0403]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.109
- object: jar_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0403]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.109
- object: jar_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0033]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.109
- object: jar_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0033]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.109
- object: jar_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0185]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.109
- object: jar_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0185]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.109
- object: jar_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0028]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.109
- object: jar_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0028]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.109
- object: jar_03
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0275]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.109
- object: jar_03
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0275]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.109
- object: jar_03
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.0345]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.109
- object: jar_03
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.0475]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.109
- object: jar_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0323]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.109
- object: jar_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0323]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.109
- object: jar_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0113]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.109
- object: jar_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0113]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.109
- object: jar_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0269]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.098
- object: jar_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0109]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.098
- object: jar_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0109]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.098
- object: jar_05
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.056]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.102
- object: jar_05
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.056]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.102
- object: jar_05
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.063]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.102
- object: jar_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0266]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.106
- object: jar_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0266]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.106
- object: jar_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0115]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.106
- object: jar_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0115]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.106
- object: jar_06
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.056]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.107
- object: jar_06
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.056]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.107
- object: jar_06
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.063]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.107
- object: box_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.013]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.092
- object: box_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.013]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.092
- object: box_00
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.013]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.094
- object: box_00
  type: pinch
  X_OG:
    translation: [0.0, 0.0145, 0.023]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.092
- object: box_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.1]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.088
- object: box_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.1]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.088
- object: box_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.1]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.102
- object: box_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.088
- object: box_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.024]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.088
- object: box_01
  type: pinch
  X_OG:
    translation: [0.0, 0.018, 0.11]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.088
- object: box_02
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.003]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.109
- object: box_02
  type: pinch
  X_OG:
    translation: [0.0, 0.0405, 0.011]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.109
- object: box_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.092]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.086
- object: box_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.092]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.086
- object: box_03
  type: parallel
  X_OG:
    translation: [0.0, 0.0382, 0.092]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.086
- object: box_03
  type: pinch
  X_OG:
    translation: [0.0, 0.0615, 0.102]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.086
- object: box_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0105]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.098
- object: box_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0105]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.098
- object: box_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0105]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.086
- object: box_04
  type: pinch
  X_OG:
    translation: [0.0, 0.0105, 0.0205]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.098
- object: box_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.072]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.1
- object: box_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.072]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.1
- object: box_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.1
- object: box_05
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0184]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.1
- object: box_05
  type: pinch
  X_OG:
    translation: [0.0, 0.0345, 0.082]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.1
- object: box_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.005]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.102
- object: box_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.005]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.102
- object: box_06
  type: parallel
  X_OG:
    translation: [0.0, 0.0307, 0.005]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.102
- object: box_06
  type: pinch
  X_OG:
    translation: [0.0, 0.0465, 0.009]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.102
- object: box_07
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0885]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.092
- object: box_07
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0885]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.092
- object: box_07
  type: parallel
  X_OG:
    translation: [0.0, 0.0493, 0.0885]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.092
- object: box_07
  type: pinch
  X_OG:
    translation: [0.0, 0.0835, 0.0985]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.092
- object: box_08
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0095]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.11
- object: box_08
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0095]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.11
- object: box_08
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0095]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.098
- object: box_08
  type: pinch
  X_OG:
    translation: [0.0, 0.016, 0.0195]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.11
- object: box_09
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0675]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.102
- object: box_09
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0675]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.102
- object: box_09
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.102
- object: box_09
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0175]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.102
- object: box_09
  type: pinch
  X_OG:
    translation: [0.0, 0.0295, 0.0775]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.102
- object: box_10
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0035]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.09
- object: box_10
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0035]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.09
- object: box_10
  type: parallel
  X_OG:
    translation: [0.0, 0.0418, 0.0035]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.09
- object: box_10
  type: pinch
  X_OG:
    translation: [0.0, 0.0685, 0.0135]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.09
- object: box_11
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.075]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.096
- object: box_11
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.075]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.096
- object: box_11
  type: parallel
  X_OG:
    translation: [0.0, 0.0428, 0.075]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.096
- object: box_11
  type: pinch
  X_OG:
    translation: [0.0, 0.0705, 0.085]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.096
- object: mug_00
  type: parallel
  X_OG:
    translation: [-0.025, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.102
- object: mug_00
  type: parallel
  X_OG:
    translation: [-0.025, 0.0, -0.0049]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.102
- object: mug_00
  type: parallel
  X_OG:
    translation: [-0.025, 0.0, 0.005]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.102
- object: mug_00
  type: cylindrical
  X_OG:
    translation: [-0.025, 0.0, 0.0295]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.102
- object: mug_00
  type: pinch
  X_OG:
    translation: [-0.025, 0.0, 0.0395]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.102
- object: mug_00
  type: parallel
  X_OG:
    translation: [0.0525, 0.0, 0.004]
    rpy_deg: [-90.0, 0.0, 0.0]
  width: 0.046
- object: mug_00
  type: parallel
  X_OG:
    translation: [0.0525, 0.0, 0.004]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.046
- object: mug_00
  type: pinch
  X_OG:
    translation: [0.021, 0.0, 0.0345]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.052
- object: mug_01
  type: parallel
  X_OG:
    translation: [-0.026, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.109
- object: mug_01
  type: parallel
  X_OG:
    translation: [-0.026, 0.0, 0.0044]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.109
- object: mug_01
  type: cylindrical
  X_OG:
    translation: [-0.026, 0.0, 0.024]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.109
- object: mug_01
  type: pinch
  X_OG:
    translation: [-0.026, 0.0, 0.034]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.109
- object: mug_01
  type: parallel
  X_OG:
    translation: [0.0615, 0.0, 0.008]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.048
- object: mug_01
  type: pinch
  X_OG:
    translation: [0.029, 0.0, 0.029]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.052
- object: mug_02
  type: parallel
  X_OG:
    translation: [-0.026, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.104
- object: mug_02
  type: parallel
  X_OG:
    translation: [-0.026, 0.0, 0.005]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.104
- object: mug_02
  type: cylindrical
  X_OG:
    translation: [-0.026, 0.0, 0.0295]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.104
- object: mug_02
  type: pinch
  X_OG:
    translation: [-0.026, 0.0, 0.0395]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.104
- object: mug_02
  type: parallel
  X_OG:
    translation: [0.055, 0.0, 0.008]
    rpy_deg: [-90.0, 0.0, 0.0]
  width: 0.046
- object: mug_02
  type: parallel
  X_OG:
    translation: [0.055, 0.0, 0.008]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.046
- object: mug_02
  type: pinch
  X_OG:
    translation: [0.021, 0.0, 0.0345]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.052
- object: mug_03
  type: parallel
  X_OG:
    translation: [-0.028, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.105
- object: mug_03
  type: parallel
  X_OG:
    translation: [-0.028, 0.0, -0.0052]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.105
- object: mug_03
  type: parallel
  X_OG:
    translation: [-0.028, 0.0, 0.0052]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.105
- object: mug_03
  type: cylindrical
  X_OG:
    translation: [-0.028, 0.0, 0.032]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.105
- object: mug_03
  type: pinch
  X_OG:
    translation: [-0.028, 0.0, 0.042]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.105
- object: mug_03
  type: parallel
  X_OG:
    translation: [0.061, 0.0, 0.0055]
    rpy_deg: [-90.0, 0.0, 0.0]
  width: 0.05
- object: mug_03
  type: parallel
  X_OG:
    translation: [0.061, 0.0, 0.0055]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.05
- object: mug_03
  type: pinch
  X_OG:
    translation: [0.025, 0.0, 0.037]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.052
- object: mug_04
  type: parallel
  X_OG:
    translation: [-0.027, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.107
- object: mug_04
  type: cylindrical
  X_OG:
    translation: [-0.027, 0.0, 0.025]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.107
- object: mug_04
  type: pinch
  X_OG:
    translation: [-0.027, 0.0, 0.035]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.107
- object: mug_04
  type: parallel
  X_OG:
    translation: [0.0635, 0.0, 0.0075]
    rpy_deg: [-90.0, 0.0, 0.0]
  width: 0.048
- object: mug_04
  type: parallel
  X_OG:
    translation: [0.0635, 0.0, 0.0075]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.048
- object: mug_04
  type: pinch
  X_OG:
    translation: [0.029, 0.0, 0.03]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.052
- object: mug_05
  type: parallel
  X_OG:
    translation: [-0.027, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.107
- object: mug_05
  type: parallel
  X_OG:
    translation: [-0.027, 0.0, -0.0054]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.107
- object: mug_05
  type: parallel
  X_OG:
    translation: [-0.027, 0.0, 0.0055]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.107
- object: mug_05
  type: cylindrical
  X_OG:
    translation: [-0.027, 0.0, 0.0345]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.107
- object: mug_05
  type: pinch
  X_OG:
    translation: [-0.027, 0.0, 0.0445]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.107
- object: mug_05
  type: parallel
  X_OG:
    translation: [0.062, 0.0, 0.0065]
    rpy_deg: [-90.0, 0.0, 0.0]
  width: 0.048
- object: mug_05
  type: parallel
  X_OG:
    translation: [0.062, 0.0, 0.0065]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.048
- object: mug_05
  type: pinch
  X_OG:
    translation: [0.027, 0.0, 0.0395]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.052
- object: mug_06
  type: parallel
  X_OG:
    translation: [-0.024, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.102
- object: mug_06
  type: cylindrical
  X_OG:
    translation: [-0.024, 0.0, 0.0205]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.102
- object: mug_06
  type: pinch
  X_OG:
    translation: [-0.024, 0.0, 0.0305]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.102
- object: mug_06
  type: pinch
  X_OG:
    translation: [0.022, 0.0, 0.0255]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.052
- object: jug_00
  type: parallel
  X_OG:
    translation: [-0.026, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.107
- object: jug_00
  type: cylindrical
  X_OG:
    translation: [-0.026, 0.0, 0.0845]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.11
- object: jug_00
  type: parallel
  X_OG:
    translation: [0.0745, 0.0, 0.0097]
    rpy_deg: [-90.0, 0.0, 0.0]
  width: 0.048
- object: jug_00
  type: parallel
  X_OG:
    translation: [0.0745, 0.0, 0.0484]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.048
- object: jug_01
  type: parallel
  X_OG:
    translation: [-0.024, 0.0, -0.0412]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.109
- object: jug_01
  type: parallel
  X_OG:
    translation: [-0.024, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.109
- object: jug_01
  type: cylindrical
  X_OG:
    translation: [-0.024, 0.0, 0.083]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.106
- object: jug_01
  type: parallel
  X_OG:
    translation: [0.0685, 0.0, 0.0096]
    rpy_deg: [-90.0, 0.0, 0.0]
  width: 0.048
- object: jug_01
  type: parallel
  X_OG:
    translation: [0.0685, 0.0, 0.0475]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.048
- object: jug_02
  type: parallel
  X_OG:
    translation: [-0.025, 0.0, -0.0294]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.107
- object: jug_02
  type: cylindrical
  X_OG:
    translation: [-0.025, 0.0, 0.0535]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.102
- object: jug_02
  type: parallel
  X_OG:
    translation: [0.0665, 0.0, 0.0069]
    rpy_deg: [-90.0, 0.0, 0.0]
  width: 0.048
- object: jug_02
  type: parallel
  X_OG:
    translation: [0.0665, 0.0, 0.0295]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.048
- object: jug_03
  type: parallel
  X_OG:
    translation: [-0.025, 0.0, -0.0414]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.107
- object: jug_03
  type: parallel
  X_OG:
    translation: [-0.025, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.105
- object: jug_03
  type: cylindrical
  X_OG:
    translation: [-0.025, 0.0, 0.0835]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.106
- object: jug_03
  type: parallel
  X_OG:
    translation: [0.0685, 0.0, 0.0096]
    rpy_deg: [-90.0, 0.0, 0.0]
  width: 0.05
- object: jug_03
  type: parallel
  X_OG:
    translation: [0.0685, 0.0, 0.0478]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.05
- object: jug_04
  type: parallel
  X_OG:
    translation: [-0.021, 0.0, -0.0428]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.109
- object: jug_04
  type: parallel
  X_OG:
    translation: [-0.021, 0.0, 0.0]
    rpy_deg: [90.0, 0.0, 180.0]
  width: 0.109
- object: jug_04
  type: cylindrical
  X_OG:
    translation: [-0.021, 0.0, 0.087]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.105
- object: jug_04
  type: parallel
  X_OG:
    translation: [0.0715, 0.0, 0.0099]
    rpy_deg: [-90.0, 0.0, 0.0]
  width: 0.048
- object: jug_04
  type: parallel
  X_OG:
    translation: [0.0715, 0.0, 0.05]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.048
- object: jug_05
  type: parallel
  X_OG:
    translation: [-0.0225, 0.0, -0.0364]
    rpy_deg: [90.0, 0.0, 90.0]
  width: 0.107
- object: jug_05
  type: cylindrical
  X_OG:
    translation: [-0.0225, 0.0, 0.071]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.104
- object: jug_05
  type: parallel
  X_OG:
    translation: [0.0665, 0.0, 0.0085]
    rpy_deg: [-90.0, 0.0, 0.0]
  width: 0.048
- object: jug_05
  type: parallel
  X_OG:
    translation: [0.0665, 0.0, 0.0402]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.048
- object: pot_00
  type: parallel
  X_OG:
    translation: [0.121, 0.0, 0.036]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.05
- object: pot_00
  type: parallel
  X_OG:
    translation: [0.121, 0.0205, 0.036]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.048
- object: pot_00
  type: parallel
  X_OG:
    translation: [-0.121, -0.0205, 0.036]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.048
- object: pot_01
  type: parallel
  X_OG:
    translation: [0.105, 0.0192, 0.0365]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.044
- object: pot_01
  type: parallel
  X_OG:
    translation: [-0.105, 0.0, 0.0365]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.046
- object: pot_04
  type: parallel
  X_OG:
    translation: [0.087, 0.0, 0.0195]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.039
- object: pot_04
  type: parallel
  X_OG:
    translation: [-0.087, 0.0, 0.0195]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.039
- object: pot_04
  type: parallel
  X_OG:
    translation: [0.0, 0.0, -0.0042]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.109
- object: pot_05
  type: parallel
  X_OG:
    translation: [0.099, 0.0, 0.04]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.041
- object: pot_05
  type: parallel
  X_OG:
    translation: [-0.099, 0.0, 0.04]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.041
- object: pan_00
  type: parallel
  X_OG:
    translation: [0.025, 0.0, 0.0135]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.058
- object: pan_00
  type: parallel
  X_OG:
    translation: [0.03, 0.0, 0.0135]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.058
- object: pan_00
  type: parallel
  X_OG:
    translation: [0.05, 0.0, 0.0135]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.058
- object: pan_01
  type: pinch
  X_OG:
    translation: [0.059, 0.0, 0.016]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.066
- object: pan_01
  type: pinch
  X_OG:
    translation: [0.064, 0.0, 0.016]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.066
- object: pan_01
  type: pinch
  X_OG:
    translation: [0.084, 0.0, 0.016]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.066
- object: pan_02
  type: parallel
  X_OG:
    translation: [0.032, 0.0, 0.0115]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.054
- object: pan_02
  type: parallel
  X_OG:
    translation: [0.037, 0.0, 0.0115]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.054
- object: pan_02
  type: parallel
  X_OG:
    translation: [0.057, 0.0, 0.0115]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.056
- object: pan_03
  type: pinch
  X_OG:
    translation: [0.024, 0.0, 0.0225]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.062
- object: pan_03
  type: pinch
  X_OG:
    translation: [0.029, 0.0, 0.0225]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.062
- object: pan_03
  type: pinch
  X_OG:
    translation: [0.049, 0.0, 0.0225]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.062
- object: pan_04
  type: parallel
  X_OG:
    translation: [0.0135, 0.0, 0.0175]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.06
- object: pan_04
  type: parallel
  X_OG:
    translation: [0.0185, 0.0, 0.0175]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.06
- object: pan_04
  type: parallel
  X_OG:
    translation: [0.0385, 0.0, 0.0175]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.06
- object: pan_05
  type: pinch
  X_OG:
    translation: [0.0095, 0.0, 0.0135]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.066
- object: pan_05
  type: pinch
  X_OG:
    translation: [0.0145, 0.0, 0.0135]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.066
- object: pan_05
  type: pinch
  X_OG:
    translation: [0.0345, 0.0, 0.0135]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.066
- object: hammer_00
  type: parallel
  X_OG:
    translation: [-0.0943, 0.0297, 0.0095]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.062
- object: hammer_00
  type: parallel
  X_OG:
    translation: [-0.0943, -0.0297, 0.0095]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.062
- object: hammer_00
  type: parallel
  X_OG:
    translation: [-0.0588, 0.0, 0.0095]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.052
- object: hammer_00
  type: parallel
  X_OG:
    translation: [-0.0358, 0.0, 0.0095]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.052
- object: hammer_00
  type: parallel
  X_OG:
    translation: [-0.0236, 0.0, 0.0095]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.052
- object: hammer_01
  type: parallel
  X_OG:
    translation: [-0.1055, 0.0318, 0.007]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.066
- object: hammer_01
  type: parallel
  X_OG:
    translation: [-0.1055, -0.0318, 0.007]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.066
- object: hammer_01
  type: parallel
  X_OG:
    translation: [-0.0675, 0.0, 0.007]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.052
- object: hammer_01
  type: parallel
  X_OG:
    translation: [-0.0445, 0.0, 0.007]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.052
- object: hammer_01
  type: parallel
  X_OG:
    translation: [-0.0261, 0.0, 0.007]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.052
- object: hammer_02
  type: parallel
  X_OG:
    translation: [-0.0895, 0.0255, 0.01]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.062
- object: hammer_02
  type: parallel
  X_OG:
    translation: [-0.0895, -0.0255, 0.01]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.062
- object: hammer_02
  type: parallel
  X_OG:
    translation: [-0.0545, 0.0, 0.01]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.056
- object: hammer_02
  type: parallel
  X_OG:
    translation: [-0.0315, 0.0, 0.01]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.056
- object: hammer_02
  type: parallel
  X_OG:
    translation: [-0.0223, 0.0, 0.01]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.056
- object: hammer_03
  type: parallel
  X_OG:
    translation: [-0.084, 0.0279, 0.006]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.068
- object: hammer_03
  type: parallel
  X_OG:
    translation: [-0.084, -0.0279, 0.006]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.068
- object: hammer_03
  type: parallel
  X_OG:
    translation: [-0.045, 0.0, 0.006]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.054
- object: hammer_03
  type: parallel
  X_OG:
    translation: [-0.022, 0.0, 0.006]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.054
- object: hammer_03
  type: parallel
  X_OG:
    translation: [-0.0192, 0.0, 0.006]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.054
- object: hammer_04
  type: parallel
  X_OG:
    translation: [-0.1162, 0.0276, 0.0065]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.068
- object: hammer_04
  type: parallel
  X_OG:
    translation: [-0.1162, -0.0276, 0.0065]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.068
- object: hammer_04
  type: parallel
  X_OG:
    translation: [-0.0777, 0.0, 0.0065]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.056
- object: hammer_04
  type: parallel
  X_OG:
    translation: [-0.0547, 0.0, 0.0065]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.056
- object: hammer_04
  type: parallel
  X_OG:
    translation: [-0.0291, 0.0, 0.0065]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.056
- object: hammer_05
  type: parallel
  X_OG:
    translation: [-0.0895, 0.0354, 0.009]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.062
- object: hammer_05
  type: parallel
  X_OG:
    translation: [-0.0895, -0.0354, 0.009]
    rpy_deg: [180.0, 0.0, 180.0]
  width: 0.062
- object: hammer_05
  type: parallel
  X_OG:
    translation: [-0.0535, 0.0, 0.009]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.058
- object: hammer_05
  type: parallel
  X_OG:
    translation: [-0.0305, 0.0, 0.009]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.058
- object: hammer_05
  type: parallel
  X_OG:
    translation: [-0.0219, 0.0, 0.009]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.058
- object: tool_00
  type: pinch
  X_OG:
    translation: [0.009, 0.0, 0.007]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.064
- object: tool_00
  type: pinch
  X_OG:
    translation: [0.027, 0.0, 0.007]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.064
- object: tool_00
  type: pinch
  X_OG:
    translation: [0.0236, 0.0, 0.007]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.064
- object: tool_01
  type: parallel
  X_OG:
    translation: [-0.066, 0.0, 0.0105]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.107
- object: tool_01
  type: parallel
  X_OG:
    translation: [-0.081, 0.0, 0.0105]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.107
- object: tool_01
  type: pinch
  X_OG:
    translation: [-0.014, 0.0, 0.0105]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.056
- object: tool_01
  type: pinch
  X_OG:
    translation: [0.004, 0.0, 0.0105]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.056
- object: tool_01
  type: pinch
  X_OG:
    translation: [0.0036, 0.0, 0.0105]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.056
- object: tool_02
  type: parallel
  X_OG:
    translation: [-0.0595, 0.0, 0.0095]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.094
- object: tool_02
  type: parallel
  X_OG:
    translation: [-0.0788, 0.0, 0.0095]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.094
- object: tool_02
  type: pinch
  X_OG:
    translation: [0.001, 0.0, 0.0095]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.062
- object: tool_02
  type: pinch
  X_OG:
    translation: [0.019, 0.0, 0.0095]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.062
- object: tool_02
  type: pinch
  X_OG:
    translation: [0.0147, 0.0, 0.0095]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.062
- object: tool_03
  type: parallel
  X_OG:
    translation: [-0.078, 0.0, 0.008]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.08
- object: tool_03
  type: parallel
  X_OG:
    translation: [-0.1113, 0.0, 0.008]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.08
- object: tool_03
  type: pinch
  X_OG:
    translation: [0.0105, 0.0, 0.001]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.064
- object: tool_03
  type: pinch
  X_OG:
    translation: [0.0285, 0.0, 0.001]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.064
- object: tool_03
  type: pinch
  X_OG:
    translation: [0.0353, 0.0, 0.001]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.064
- object: tool_04
  type: parallel
  X_OG:
    translation: [-0.0922, 0.0, 0.0085]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.109
- object: tool_04
  type: pinch
  X_OG:
    translation: [-0.0035, 0.0, 0.0085]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.058
- object: tool_04
  type: pinch
  X_OG:
    translation: [0.0145, 0.0, 0.0085]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.058
- object: tool_04
  type: pinch
  X_OG:
    translation: [0.0165, 0.0, 0.0085]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.058
- object: tool_05
  type: parallel
  X_OG:
    translation: [-0.058, 0.0, 0.0105]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.086
- object: tool_05
  type: parallel
  X_OG:
    translation: [-0.0772, 0.0, 0.0105]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.086
- object: tool_05
  type: pinch
  X_OG:
    translation: [0.0025, 0.0, 0.0105]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.062
- object: tool_05
  type: pinch
  X_OG:
    translation: [0.0205, 0.0, 0.0105]
    rpy_deg: [-180.0, 0.0, -90.0]
  width: 0.062
- object: tool_05
  type: pinch
  X_OG:
    translation: [0.0153, 0.0, 0.0105]
    rpy_deg: [180.0, 0.0, 90.0]
  width: 0.062
- object: pebble_00
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0005, 0.0031]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.082
- object: pebble_00
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0005, 0.0031]
    rpy_deg: [180.0, 0.0, 59.99999999999999]
  width: 0.094
- object: pebble_00
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0005, 0.0031]
    rpy_deg: [-180.0, 0.0, 119.99999999999999]
  width: 0.098
- object: pebble_00
  type: pinch
  X_OG:
    translation: [0.0, 0.0005, 0.0131]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.084
- object: pebble_01
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0082]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.084
- object: pebble_01
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0082]
    rpy_deg: [180.0, 0.0, 59.99999999999999]
  width: 0.094
- object: pebble_01
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0082]
    rpy_deg: [-180.0, 0.0, 119.99999999999999]
  width: 0.094
- object: pebble_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0058]
    rpy_deg: [90.0, 0.0, -90.0]
  width: 0.094
- object: pebble_01
  type: parallel
  X_OG:
    translation: [0.0, 0.0, 0.0058]
    rpy_deg: [90.0, 0.0, 0.0]
  width: 0.084
- object: pebble_01
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.0182]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.084
- object: pebble_02
  type: cylindrical
  X_OG:
    translation: [0.0002, 0.0, 0.0113]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.088
- object: pebble_02
  type: cylindrical
  X_OG:
    translation: [0.0002, 0.0, 0.0113]
    rpy_deg: [180.0, 0.0, 59.99999999999999]
  width: 0.096
- object: pebble_02
  type: cylindrical
  X_OG:
    translation: [0.0002, 0.0, 0.0113]
    rpy_deg: [-180.0, 0.0, 119.99999999999999]
  width: 0.094
- object: pebble_02
  type: pinch
  X_OG:
    translation: [0.0002, 0.0, 0.0113]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.09
- object: pebble_03
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0082]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.1
- object: pebble_03
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0082]
    rpy_deg: [180.0, 0.0, 59.99999999999999]
  width: 0.09
- object: pebble_03
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.0082]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.096
- object: pebble_04
  type: cylindrical
  X_OG:
    translation: [0.0001, 0.0003, 0.0062]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.086
- object: pebble_04
  type: cylindrical
  X_OG:
    translation: [0.0001, 0.0003, 0.0062]
    rpy_deg: [180.0, 0.0, 59.99999999999999]
  width: 0.102
- object: pebble_04
  type: cylindrical
  X_OG:
    translation: [0.0001, 0.0003, 0.0062]
    rpy_deg: [-180.0, 0.0, 119.99999999999999]
  width: 0.098
- object: pebble_04
  type: pinch
  X_OG:
    translation: [0.0001, 0.0003, 0.0098]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.086
- object: pebble_05
  type: cylindrical
  X_OG:
    translation: [0.0002, 0.0, 0.0085]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.092
- object: pebble_05
  type: cylindrical
  X_OG:
    translation: [0.0002, 0.0, 0.0085]
    rpy_deg: [-180.0, 0.0, 119.99999999999999]
  width: 0.09
- object: pebble_05
  type: pinch
  X_OG:
    translation: [0.0002, 0.0, 0.0085]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.09
- object: pebble_06
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0094]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.092
- object: pebble_06
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0094]
    rpy_deg: [180.0, 0.0, 59.99999999999999]
  width: 0.094
- object: pebble_06
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0094]
    rpy_deg: [-180.0, 0.0, 119.99999999999999]
  width: 0.096
- object: pebble_06
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.0094]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.094
- object: pebble_07
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0045]
    rpy_deg: [180.0, 0.0, 0.0]
  width: 0.08
- object: pebble_07
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0045]
    rpy_deg: [180.0, 0.0, 59.99999999999999]
  width: 0.088
- object: pebble_07
  type: cylindrical
  X_OG:
    translation: [0.0, 0.0, 0.0045]
    rpy_deg: [-180.0, 0.0, 119.99999999999999]
  width: 0.088
- object: pebble_07
  type: pinch
  X_OG:
    translation: [0.0, 0.0, 0.0115]
    rpy_deg: [180.0, 0.0, 29.999999999999996]
  width: 0.08
