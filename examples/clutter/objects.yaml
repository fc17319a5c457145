# Objects for `partgrasp evaluate-clutter`: the novel set's easy and irregular objects
# (examples/novel/objects.yaml; models and rest orientations as there, ceilings left out).
# The hard group is left out: 15-47 cm across (wider than the 110 mm opening); the frying
# pan (46.5 cm), casserole (31 cm) and saucepan (30 cm) do not fit a 30 x 30 cm area at all.
objects:
  - name: thermos
    model: package://partgrasp_drake/objects/novel/thermos.sdf
    group: easy
  - name: wine_bottle
    model: package://partgrasp_drake/objects/novel/wine_bottle.sdf
    group: easy
  - name: hex_tin
    model: package://partgrasp_drake/objects/novel/hex_tin.sdf
    group: easy
  - name: gable_carton
    model: package://partgrasp_drake/objects/novel/gable_carton.sdf
    group: easy
  - name: tumbler
    model: package://partgrasp_drake/objects/novel/tumbler.sdf
    group: easy
  - name: pepper_grinder
    model: package://partgrasp_drake/objects/novel/pepper_grinder.sdf
    group: easy
  - name: spice_jar
    model: package://partgrasp_drake/objects/novel/spice_jar.sdf
    group: easy
  - name: soap_bottle
    model: package://partgrasp_drake/objects/novel/soap_bottle.sdf
    group: easy
  - name: goblet
    model: package://partgrasp_drake/objects/novel/goblet.sdf
    group: easy
  - name: traffic_cone
    model: package://partgrasp_drake/objects/novel/traffic_cone.sdf
    group: easy
  - name: blob_long
    model: package://partgrasp_drake/objects/novel/blob_long.sdf
    group: irregular
  - name: blob_tall
    model: package://partgrasp_drake/objects/novel/blob_tall.sdf
    group: irregular
  - name: blob_slab
    model: package://partgrasp_drake/objects/novel/blob_slab.sdf
    group: irregular
  - name: blob_facet
    model: package://partgrasp_drake/objects/novel/blob_facet.sdf
    group: irregular
  - name: blob_lean
    model: package://partgrasp_drake/objects/novel/blob_lean.sdf
    group: irregular
  - name: union_a
    model: package://partgrasp_drake/objects/novel/union_a.sdf
    group: irregular
  - name: union_b
    model: package://partgrasp_drake/objects/novel/union_b.sdf
    group: irregular
  - name: union_c
    model: package://partgrasp_drake/objects/novel/union_c.sdf
    group: irregular
  - name: toy_duck
    model: package://partgrasp_drake/objects/novel/toy_duck.sdf
    group: irregular
  - name: trigger_sprayer
    model: package://partgrasp_drake/objects/novel/trigger_sprayer.sdf
    group: irregular
