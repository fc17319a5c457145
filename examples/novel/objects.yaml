# Novel objects for `partgrasp evaluate --objects examples/novel/objects.yaml`: 33 household
# shapes of our own, in three groups, disjoint from the training library
# (examples/library/README.md: its families and parameter ranges); none is one of the
# proof-of-concept objects (examples/poc/demos.yaml: upright cylinders r 3.4-3.6 cm x
# 10/16/24 cm and a 5 x 8 x 12 cm box). Every object is either of a kind the library does
# not have or outside the library's ranges for its kind; "disjoint" below says which.
# Models: models/objects/novel/ (single rigid links of primitives and convex meshes, mu 0.8,
# frame O at the centre of the bounding box, z up). Generated, with this file, by
# examples/novel/make_objects.py: edit that, not this file.
#
# easy (10): isolated upright shapes narrower than 9 cm, grasped from above at the top
#   centre or from the side.
# hard (13): wider than the 110 mm opening (body or footprint > 12 cm in every horizontal
#   direction), with a handle, neck, column or bar to take: the naive centroid grasp
#   (top-down at the bounding-box centre, 2 cm below the top, 110 mm open, closing across the
#   narrower side) collides or closes on nothing; a part must be chosen.
# irregular (10): random convex blobs (hulls of random points, proportions outside the
#   library's pebbles), unions of random convex primitives, and "real-looking" unions of
#   convex pieces (a toy duck, a trigger sprayer).
#
# ceiling: the hand-designed grasp of the object (X_OG: xyz in metres and Drake roll-pitch-yaw
#   in degrees of the gripper frame G in O; width: the pre-grasp opening in metres) that
#   succeeded 10/10 in simulation at --pad-friction 0.5 over the evaluation's placements
#   (seed 0, trials 0-9): examples/novel/check_ceilings.py, results in ceilings.json.
#   The planners are not told it: it is the bar for them.
#
# name            size (cm)            mass
# -- easy ------------------------------------------------------------------------------------
# thermos           7.4 x   7.4 x  22.5  0.580 kg
#     what: vacuum flask: body r 3.5 cm x 18 cm, cup-lid r 3.7 cm x 4.5 cm on top (22.5 cm
#       tall)
#     part: a long cylinder section seen from the side, G at mid-body
#     disjoint: kept from the first set: 22.5 cm tall, beyond every can (h <= 20 cm); as a jar,
#       its body (18 cm) and lid (4.5 cm) are beyond the jar's (<= 15 and <= 2.5 cm)
# wine_bottle       7.4 x   7.4 x  24.0  0.428 kg
#     what: wine bottle: body r 3.7 cm x 12.3 cm, rounded (ogive) shoulder 3.3 cm, long neck r
#       1.45 cm x 6.8 cm, lip r 1.65 cm (24 cm tall)
#     part: the body band seen from the side, G at 6.5 cm height
#     disjoint: a bottle with a 6.8 cm neck (library bottles: 2-5 cm) and a rounded shoulder
#       (library: conical frusta)
# hex_tin           8.8 x   7.6 x  13.2  0.268 kg
#     what: hexagonal tea tin: prism 7.2 cm across the flats x 11 cm, hexagonal lid 7.6 cm
#       across the flats x 2 cm (13.2 cm tall)
#     part: the lid from above, closing across two flats, G 1.5 cm below the top
#     disjoint: a hexagonal prism: the library's containers are round (cans, jars) or
#       rectangular (boxes)
# gable_carton      7.5 x   7.5 x  21.2  0.433 kg
#     what: milk carton: 7.5 x 7.5 x 17.3 cm box with a gable top (2.5 cm) and a sealed fin
#       (21.2 cm tall)
#     part: the box's flat faces from the side, G at 9 cm height
#     disjoint: a 7.5 cm square section: wider than the library's tall boxes (x <= 7 cm),
#       taller than its cubes (<= 8 cm), narrower than its cartons (y >= 15 cm); no gable tops
#       in the library
# tumbler           8.4 x   8.4 x  13.0  0.308 kg
#     what: drinking tumbler (solid, with its drink): frustum r 3 cm at the bottom widening to
#       r 4.2 cm at the top, 13 cm tall
#     part: the rim band from above, G 1.5 cm below the top
#     disjoint: widens upward (library jugs narrow upward, cans and jars are straight)
# pepper_grinder    5.8 x   5.8 x  18.3  0.323 kg
#     what: waisted pepper grinder: frustum r 2.9 -> 2.0 cm (5.3 cm), frustum r 2.0 -> 2.9 cm
#       (9.5 cm), dome cap and knob (18.3 cm tall)
#     part: the upper body from the side (it widens upward), G at 11.5 cm height
#     disjoint: a waisted (hourglass) profile: no library family narrows in the middle
# spice_jar         4.5 x   4.5 x  12.0  0.148 kg
#     what: square glass spice jar: 4.5 x 4.5 x 9.8 cm with a round cap r 2 cm x 2 cm (12 cm
#       tall)
#     part: the flat faces from the side, G at 5 cm height
#     disjoint: a 4.5 cm square section under 10 cm: smaller than the library's cubes (>= 5 cm)
#       and narrower than its tall boxes (y >= 6 cm); a box with a cap
# soap_bottle       8.0 x   4.4 x  19.0  0.338 kg
#     what: dish-soap bottle: elliptic section 8 x 4.4 cm, 15 cm, tapering to 4 x 2.8 cm at 17
#       cm, flip cap r 1.2 cm (19 cm tall)
#     part: the broad faces from the side (approach along the long axis), G at 7.5 cm height
#     disjoint: an elliptic cross-section (library bottles and cans are round)
# goblet            8.0 x   8.0 x  15.0  0.228 kg
#     what: stemmed goblet (bowl solid, with its drink): foot r 3.5 cm, stem r 0.6 cm x 7 cm,
#       bowl r 4 cm x 7.5 cm (15 cm tall)
#     part: the bowl's rim band from above, G 1.5 cm below the top
#     disjoint: a stemmed glass: no library family has a stem
# traffic_cone      8.6 x   8.6 x  17.0  0.188 kg
#     what: toy traffic cone: square base 8.6 x 8.6 x 1 cm, cone r 4 cm -> 0.8 cm, 17 cm tall
#     part: the cone from the side at 8 cm height (r 2.6 cm)
#     disjoint: a cone on a plate: no library family
# -- hard ------------------------------------------------------------------------------------
# table_lamp       15.0 x  15.0 x  22.0  0.540 kg
#     what: table lamp: steel base r 7.5 cm x 2 cm, column r 3.4 cm x 13 cm, drum shade r 7.5
#       cm x 7 cm (15 cm wide, 22 cm tall)
#     part: the column (a ~7 cm vertical cylinder) seen from the side, G at 8.5 cm height; the
#       shade (15 cm) does not fit the 11 cm opening
#     disjoint: kept from the first set: no lamps in the library
# saucepan         30.3 x  18.6 x   9.5  0.205 kg
#     what: lidded saucepan: body r 9 cm x 8.5 cm, flat lid r 9.3 cm x 1 cm (no knob: one rigid
#       link would lift by it), straight box handle 4.5 x 3 cm in section sticking out 12 cm
#       (30 x 19 cm footprint, 9.5 cm tall); light (thin aluminium): at 0.26 kg grasps beyond 8
#       cm along the handle (15 cm from the centre of mass) rotated out
#     part: the handle's top (a ~4.5 cm-wide box seen from above, like the PoC pinch), G 4 cm
#       out from the pot wall, closing across the handle
#     disjoint: kept from the first set: a lidded pot body (8.5 cm, taller than any pan's 4-7
#       cm) with one straight handle 4.5 x 3 cm in section (pans: flat handles 2.4-3.2 x
#       1.0-1.4 cm or round r <= 1.3 cm; pots: two loop handles)
# stock_pot        24.0 x  16.6 x  14.0  0.290 kg
#     what: lidded stock pot: body r 8 cm x 13 cm, flat lid r 8.3 cm x 1 cm (no knob), two box
#       side handles 5 cm wide x 3 cm thick sticking out 4 cm (24 x 17 cm footprint); light
#       (thin aluminium): at 0.35 kg a planner's grasp tilted 10 deg rotated out
#     part: a side handle's top (a ~5 cm-wide box seen from above, like the PoC pinch), closing
#       across it tangentially; or pinched between its top and bottom faces by a gripper coming
#       in level, along the pot's tangent
#     disjoint: kept from the first set: side tab handles (library pots have loop bars; README:
#       no stock pots with tab handles), body and lid 0.24 kg (library pots 0.12-0.20 kg)
# jerrycan         19.0 x  12.5 x  21.8  0.340 kg
#     what: water jerrycan: body 19 x 12.5 x 15 cm on four small feet, neck r 3.2 cm x 4 cm and
#       screw cap r 3.5 cm x 2.5 cm off-centre (5.5 cm toward one end), 21.8 cm tall
#     part: the neck and cap (a ~7 cm cylinder top seen from above, like the PoC top-down
#       grasps), G 2 cm below the cap's top
#     disjoint: kept from the first set: a 19 x 12.5 x 15 cm body is outside every box
#       proportion of the library, and no library object has an off-centre neck
# flared_vase      14.0 x  14.0 x  21.2  0.510 kg
#     what: glass vase: round body r 7 cm on a foot r 4.5 cm, neck r 3.4 cm, flared lip r 7 cm
#       x 1.2 cm at the top (14 cm wide, 21.2 cm tall)
#     part: the neck (a ~7 cm vertical cylinder) seen from the side, G at 16.5 cm height; the
#       14 cm lip does not fit the 11 cm opening
#     disjoint: kept from the first set: no vases in the library
# kettle           22.1 x  17.0 x  21.5  0.408 kg
#     what: stovetop kettle: body frustum r 8.5 -> 7.2 cm x 13 cm, low lid r 6 cm (3 mm proud),
#       spout on -x, fixed arch handle across the top (bar along y, 2 x 2.5 cm in section, 4.5
#       cm behind the axis), 22.1 x 17 x 21.5 cm
#     part: the handle bar from above, closing across its 2 cm (toward the centre of mass)
#     disjoint: no kettles in the library (README)
# watering_can     25.3 x  14.0 x  21.5  0.338 kg
#     what: watering can: body r 7 cm x 16 cm, long slanted spout with a rose on -x, handle bar
#       over the top along x (2 x 2.5 cm in section), 25.3 x 14 x 21.5 cm
#     part: the top handle bar from above over the centre of mass, closing across its 2 cm
#     disjoint: no watering cans in the library (README); its body r 7 cm is wider than any can
#       (r <= 5 cm)
# pitcher          21.8 x  14.8 x  18.0  0.309 kg
#     what: lidded pitcher: body frustum r 7.4 -> 7 cm x 17 cm, flat lid r 7.2 cm, spout block
#       on -x, C handle on +x (bar 1.4 x 2 cm, 4.7 cm off the bottom radius), 21.8 x 14.8 x 18
#       cm
#     part: the handle bar from the side, the gripper coming in level along the tangent and
#       closing radially across the bar (G at 10 cm height)
#     disjoint: a lidded jug (README: no jugs with a lid) whose body r 7.4 cm is wider than the
#       library jugs' (<= 5.5 cm) and whose handle stands 4.7 cm off the bottom radius
#       (library: 3.5-4.2 cm)
# frying_pan       46.5 x  24.0 x   4.5  0.202 kg
#     what: long-handled frying pan: body r 12 cm x 4.3 cm, flat handle 2.8 x 1.2 cm sticking
#       out 22.5 cm (46.5 x 24 cm footprint); light (thin aluminium)
#     part: the handle's root from above, 2.5 cm out from the rim, closing across the handle
#     disjoint: a pan wider (r 12 cm) than the library's (r <= 11 cm) with a longer handle
#       (22.5 cm; README: none longer than 18 cm)
# desk_lamp        14.4 x  14.4 x  22.5  0.408 kg
#     what: desk lamp: base r 7.2 cm x 2 cm, thin post r 1.1 cm, wide shade r 7.2 -> 7 cm x 6
#       cm on top (14.4 x 14.4 x 22.5 cm)
#     part: the thin post from the side, G at 9.5 cm height
#     disjoint: no lamps in the library (README)
# dumbbell         20.0 x  13.0 x  13.2  0.488 kg
#     what: dumbbell lying on its plates: two octagonal plates 13 cm across x 2.5 cm, 14 cm
#       apart, on a bar r 1.4 cm x 20 cm (20 x 13 x 13.2 cm)
#     part: the bar between the plates from above, closing across it
#     disjoint: no dumbbells in the library; it lies on its side (library: only tools and
#       mallets lie down)
# teapot           26.9 x  15.0 x  16.0  0.288 kg
#     what: drum teapot: squat round body r 7.5 cm x 11 cm with a rounded shoulder, on a foot
#       ring, low lid r 5 cm (3 mm proud, no knob), slanted spout on -x, loop handle on +x
#       rising 4.5 cm above the lid (outer bar 1.4 x 2 cm, 4.5 cm off the wall), 26.9 x 15 x 16
#       cm
#     part: the handle bar from the side, the gripper coming in level along the tangent and
#       closing radially across the bar (G at 7 cm height)
#     disjoint: no teapots in the library: a squat round body 15 cm wide (mugs r <= 4.5 cm,
#       jugs tapered frusta r <= 5.5 cm)
# casserole        31.0 x  14.4 x   6.8  0.246 kg
#     what: lidded casserole dish: rectangular body 22 x 14 x 5.8 cm, lid, two end loop handles
#       (bars 1 x 2.5 cm in section, 7 cm long, 3.5 cm off the ends), 31 x 14.4 x 6.8 cm
#     part: an end handle's bar from above, closing across it along the dish (toward the centre
#       of mass)
#     disjoint: a rectangular dish (library pots are round) with loop handles 3.5 cm off its
#       ends (library pots: 4.0-4.8 cm off a round wall)
# -- irregular -------------------------------------------------------------------------------
# blob_long        14.4 x   5.7 x   4.4  0.121 kg
#     what: random convex blob: hull of 48 random points on a dome of semi-axes 7.5 / 3.0 / 4.5
#       cm over a flat elliptic base (seed 20250109), 14.4 x 5.7 x 4.4 cm
#     part: the blob's middle from above, closing across its narrow side
#     disjoint: 14.4 cm long, semi-axis a 7.5 cm (library pebbles: a <= 4.5 cm, at most 9 cm
#       long)
# blob_tall         6.5 x   5.7 x  11.1  0.144 kg
#     what: random convex blob: hull of 48 random points on a dome of semi-axes 3.4 / 3.0 /
#       12.0 cm over a flat elliptic base (seed 20250110), 6.5 x 5.7 x 11.1 cm
#     part: the blob's middle from above, closing across its narrow side
#     disjoint: 11.1 cm tall, semi-axis c 12 cm (library pebbles: c <= 4.5 cm stretched at most
#       x 1.8, <= 8.3 cm tall)
# blob_slab        12.2 x   7.5 x   4.7  0.156 kg
#     what: random convex blob: hull of 48 random points on an ellipsoid of semi-axes 7.0 / 4.0
#       / 2.8 cm cut flat 0.6 c below its equator (seed 20250111), 12.2 x 7.5 x 4.7 cm
#     part: the blob's middle from above, closing across its narrow side
#     disjoint: 12.2 cm long, semi-axis a 7 cm (library pebbles: a <= 4.5 cm, at most 9 cm
#       long); a whole ellipsoid's points cut below its equator (pebbles: domes over their
#       base)
# blob_facet       10.4 x   8.0 x   6.5  0.161 kg
#     what: random convex blob: hull of 10 random points on a dome of semi-axes 5.5 / 4.2 / 7.5
#       cm over a flat elliptic base (seed 20250112), 10.4 x 8.0 x 6.5 cm
#     part: the blob's middle from above, closing across its narrow side
#     disjoint: only 10 random points: big facets (library pebbles: 48 points); 10.4 cm long,
#       semi-axis a 5.5 cm (pebbles: a <= 4.5 cm)
# blob_lean         9.1 x   5.6 x  11.1  0.190 kg
#     what: random leaning blob: hull of 40 random points in an elliptic cylinder (6.8 x 5.6
#       cm) sheared 3 cm over its 11 cm height (seed 20250113)
#     part: the blob's middle from the side, closing across its narrow side
#     disjoint: leaning (not a dome over its base, as every library pebble is) and 11 cm tall
#       (pebbles <= 8.3 cm)
# union_a           9.8 x  10.9 x   8.7  0.227 kg
#     what: union of random convex primitives (seed 20250114): cylinder r 3.8 x 7.0, upright
#       cylinder r 2.1 x 4.4, capsule along y r 1.2 x 6.5, sphere r 2.0 (cm)
#     part: the base piece from the side at its mid-height, from the azimuth clear of the other
#       pieces
#     disjoint: a random union of primitives: no library family
# union_b           7.2 x   6.5 x   7.5  0.148 kg
#     what: union of random convex primitives (seed 20250115): box 6.4 x 4.5 x 6.8, upright
#       cylinder r 1.9 x 2.6, lying cylinder along x r 1.3 x 5.6, box 2.8 x 3.9 x 2.8 (cm)
#     part: the base piece from the side at its mid-height, from the azimuth clear of the other
#       pieces
#     disjoint: a random union of primitives: no library family
# union_c           8.6 x   8.1 x  10.2  0.223 kg
#     what: union of random convex primitives (seed 20250116): cylinder r 3.2 x 7.9, upright
#       cylinder r 1.7 x 4.7, lying cylinder along x r 1.5 x 6.4, sphere r 2.1 (cm)
#     part: the base piece from the side at its mid-height, from the azimuth clear of the other
#       pieces
#     disjoint: a random union of primitives: no library family
# toy_duck         15.0 x   8.3 x  11.3  0.146 kg
#     what: toy duck, four convex pieces: egg body 11.3 x 8.2 x 6.6 cm (random hull, flat
#       bottom), head sphere r 2.8 cm, wedge beak, raised wedge tail (15 x 8.3 x 11.3 cm)
#     part: the body from above behind the head, closing across its 8.2 cm
#     disjoint: a toy made of convex pieces (body points: seed 20250117): no library family
# trigger_sprayer  10.0 x   5.0 x  20.5  0.363 kg
#     what: trigger spray bottle, four convex pieces: body 9 x 5 x 14.8 cm (rounded), neck r
#       1.4 cm, sprayer head with a nozzle forward, slanted trigger (10 x 5 x 20.5 cm)
#     part: the bottle body from the side (approach along its long axis), closing across its 5
#       cm
#     disjoint: a tool-like bottle with a trigger head: no library family
objects:
  - name: thermos
    model: package://partgrasp_drake/objects/novel/thermos.sdf
    group: easy
    ceiling: {xyz: [0.0, 0.0, -0.0225], rpy_deg: [90.0, 0.0, -90.0], width: 0.09}
  - name: wine_bottle
    model: package://partgrasp_drake/objects/novel/wine_bottle.sdf
    group: easy
    ceiling: {xyz: [0.0, 0.0, -0.055], rpy_deg: [90.0, 0.0, -90.0], width: 0.095}
  - name: hex_tin
    model: package://partgrasp_drake/objects/novel/hex_tin.sdf
    group: easy
    ceiling: {xyz: [0.0, 0.0, 0.051], rpy_deg: [180.0, 0.0, 90.0], width: 0.095}
  - name: gable_carton
    model: package://partgrasp_drake/objects/novel/gable_carton.sdf
    group: easy
    ceiling: {xyz: [0.0, 0.0, -0.016], rpy_deg: [90.0, 0.0, -90.0], width: 0.095}
  - name: tumbler
    model: package://partgrasp_drake/objects/novel/tumbler.sdf
    group: easy
    ceiling: {xyz: [0.0, 0.0, 0.05], rpy_deg: [180.0, 0.0, 0.0], width: 0.1}
  - name: pepper_grinder
    model: package://partgrasp_drake/objects/novel/pepper_grinder.sdf
    group: easy
    ceiling: {xyz: [0.0, 0.0, 0.0235], rpy_deg: [90.0, 0.0, -90.0], width: 0.085}
  - name: spice_jar
    model: package://partgrasp_drake/objects/novel/spice_jar.sdf
    group: easy
    ceiling: {xyz: [0.0, 0.0, -0.01], rpy_deg: [90.0, 0.0, -90.0], width: 0.07}
  - name: soap_bottle
    model: package://partgrasp_drake/objects/novel/soap_bottle.sdf
    group: easy
    ceiling: {xyz: [0.0, 0.0, -0.02], rpy_deg: [90.0, 0.0, -90.0], width: 0.07}
  - name: goblet
    model: package://partgrasp_drake/objects/novel/goblet.sdf
    group: easy
    ceiling: {xyz: [0.0, 0.0, 0.06], rpy_deg: [180.0, 0.0, 0.0], width: 0.1}
  - name: traffic_cone
    model: package://partgrasp_drake/objects/novel/traffic_cone.sdf
    group: easy
    ceiling: {xyz: [0.0, 0.0, -0.005], rpy_deg: [90.0, 0.0, -90.0], width: 0.075}
  - name: table_lamp
    model: package://partgrasp_drake/objects/novel/table_lamp.sdf
    group: hard
    ceiling: {xyz: [0.0, 0.0, -0.025], rpy_deg: [90.0, 0.0, -90.0], width: 0.09}
  - name: saucepan
    model: package://partgrasp_drake/objects/novel/saucepan.sdf
    group: hard
    ceiling: {xyz: [0.0715, 0.0, 0.0225], rpy_deg: [180.0, 0.0, 90.0], width: 0.07}
  - name: stock_pot
    model: package://partgrasp_drake/objects/novel/stock_pot.sdf
    group: hard
    ceiling: {xyz: [0.1, 0.0, 0.035], rpy_deg: [90.0, 90.0, 0.0], width: 0.055}
  - name: jerrycan
    model: package://partgrasp_drake/objects/novel/jerrycan.sdf
    group: hard
    ceiling: {xyz: [0.055, 0.0, 0.089], rpy_deg: [180.0, 0.0, 0.0], width: 0.09}
  - name: flared_vase
    model: package://partgrasp_drake/objects/novel/flared_vase.sdf
    group: hard
    ceiling: {xyz: [0.0, 0.0, 0.059], rpy_deg: [90.0, 0.0, -90.0], width: 0.09}
  - name: kettle
    model: package://partgrasp_drake/objects/novel/kettle.sdf
    group: hard
    ceiling: {xyz: [0.070646, 0.0, 0.095], rpy_deg: [180.0, 0.0, 0.0], width: 0.05}
  - name: watering_can
    model: package://partgrasp_drake/objects/novel/watering_can.sdf
    group: hard
    ceiling: {xyz: [0.0445, 0.0, 0.095], rpy_deg: [180.0, 0.0, 90.0], width: 0.05}
  - name: pitcher
    model: package://partgrasp_drake/objects/novel/pitcher.sdf
    group: hard
    ceiling: {xyz: [0.102, 0.0, 0.01], rpy_deg: [90.0, 0.0, 0.0], width: 0.045}
  - name: frying_pan
    model: package://partgrasp_drake/objects/novel/frying_pan.sdf
    group: hard
    ceiling: {xyz: [0.0325, 0.0, 0.0135], rpy_deg: [180.0, 0.0, 90.0], width: 0.06}
  - name: desk_lamp
    model: package://partgrasp_drake/objects/novel/desk_lamp.sdf
    group: hard
    ceiling: {xyz: [0.0, 0.0, -0.0175], rpy_deg: [90.0, 0.0, -90.0], width: 0.05}
  - name: dumbbell
    model: package://partgrasp_drake/objects/novel/dumbbell.sdf
    group: hard
    ceiling: {xyz: [0.0, 0.0, 0.001], rpy_deg: [180.0, 0.0, 90.0], width: 0.06}
  - name: teapot
    model: package://partgrasp_drake/objects/novel/teapot.sdf
    group: hard
    ceiling: {xyz: [0.127374, 0.0, -0.01], rpy_deg: [90.0, 0.0, 0.0], width: 0.035}
  - name: casserole
    model: package://partgrasp_drake/objects/novel/casserole.sdf
    group: hard
    ceiling: {xyz: [0.15, 0.0, 0.0135], rpy_deg: [180.0, 0.0, 0.0], width: 0.03}
  - name: blob_long
    model: package://partgrasp_drake/objects/novel/blob_long.sdf
    group: irregular
    ceiling: {xyz: [-0.00094, 0.0, 0.00309], rpy_deg: [180.0, 0.0, 90.0], width: 0.08}
  - name: blob_tall
    model: package://partgrasp_drake/objects/novel/blob_tall.sdf
    group: irregular
    ceiling: {xyz: [0.0, 0.0, 0.000295], rpy_deg: [180.0, 0.0, 90.0], width: 0.08}
  - name: blob_slab
    model: package://partgrasp_drake/objects/novel/blob_slab.sdf
    group: irregular
    ceiling: {xyz: [0.001655, 0.000435, 0.00175], rpy_deg: [180.0, 0.0, 90.0], width: 0.1}
  - name: blob_facet
    model: package://partgrasp_drake/objects/novel/blob_facet.sdf
    group: irregular
    ceiling: {xyz: [0.0, 0.0, 0.00032], rpy_deg: [180.0, 0.0, 90.0], width: 0.104}
  - name: blob_lean
    model: package://partgrasp_drake/objects/novel/blob_lean.sdf
    group: irregular
    ceiling: {xyz: [0.004505, 0.0, 0.0043], rpy_deg: [90.0, 0.0, -90.0], width: 0.08}
  - name: union_a
    model: package://partgrasp_drake/objects/novel/union_a.sdf
    group: irregular
    ceiling: {xyz: [-0.011139, -0.016344, -0.007534], rpy_deg: [90.0, 0.0, 90.0], width: 0.1}
  - name: union_b
    model: package://partgrasp_drake/objects/novel/union_b.sdf
    group: irregular
    ceiling: {xyz: [0.003947, 0.008796, -0.00234], rpy_deg: [90.0, 0.0, -90.0], width: 0.1}
  - name: union_c
    model: package://partgrasp_drake/objects/novel/union_c.sdf
    group: irregular
    ceiling: {xyz: [0.010893, 0.004528, -0.010077], rpy_deg: [90.0, 0.0, -90.0], width: 0.1}
  - name: toy_duck
    model: package://partgrasp_drake/objects/novel/toy_duck.sdf
    group: irregular
    ceiling: {xyz: [0.03, -0.000035, -0.0165], rpy_deg: [180.0, 0.0, 90.0], width: 0.1}
  - name: trigger_sprayer
    model: package://partgrasp_drake/objects/novel/trigger_sprayer.sdf
    group: irregular
    ceiling: {xyz: [0.005, 0.0, -0.0325], rpy_deg: [90.0, 0.0, -90.0], width: 0.08}
