# Proof of concept of Detry et al., Sec. V: seven two-finger grasps demonstrated
# on four objects, three upright cylinders of different sizes and a box.
#
# How we read the paper's grasp types (its Fig. 5b is not reproducible from the
# text): grasps 1-3 are "cylindrical", 4-6 "parallel", 7 "pinch", and "for the
# cylinders, both sideways and top-down grasps are demonstrated". The paper ties
# the parallel grasp to Fig. 2 (bottles, cans and jars seized by their side,
# where the relevant extent is the length of the cylinder, i.e. ROIs growing
# *along* the palm), and the cylindrical grasp to ROIs growing *perpendicular*
# to the palm. So: grasps 1-3 = top-down ("cylindrical") grasps on the three
# cylinders, grasps 4-6 = side ("parallel") grasps on the three cylinders,
# grasp 7 = the pinch grasp on the box.
#
# Sizes are chosen so that the paper's point can show: the cylinders' radii
# differ by only 1 mm (T / 20) while their heights differ a lot, so the small
# ROIs of the side grasps see nearly the same band of surface on all three
# (and so do the shallow ROIs of the top grasps), while the long ROIs
# (14 and 22 cm along the palm) reach the ends of the 10 cm and 16 cm
# cylinders but not of the 24 cm one.
#
# Frames: O at each object's centre (z along the cylinder axis). Top-down
# grasps put G 2 cm below the top face, z_G = -z_O (rpy 180, 0, 0); side grasps
# put G on the axis at mid-height, approaching along -x_O with the fingers
# closing along y_O (rpy 90, 0, -90).
objects:
  cylinder_small:  {model: "package://partgrasp_drake/objects/poc/cylinder_small.sdf"}   # r 3.4 cm, h 10 cm
  cylinder_medium: {model: "package://partgrasp_drake/objects/poc/cylinder_medium.sdf"}  # r 3.5 cm, h 16 cm
  cylinder_large:  {model: "package://partgrasp_drake/objects/poc/cylinder_large.sdf"}   # r 3.6 cm, h 24 cm
  box:             {model: "package://partgrasp_drake/objects/poc/box.sdf"}              # 5 x 8 x 12 cm
grasps:
  # 1-3: top-down grasps on the cylinders ("cylindrical" ROIs: 3, growing along z)
  - {object: cylinder_small,  type: cylindrical, width: 0.09, X_OG: {translation: [0, 0, 0.03], rpy_deg: [180, 0, 0]}}
  - {object: cylinder_medium, type: cylindrical, width: 0.09, X_OG: {translation: [0, 0, 0.06], rpy_deg: [180, 0, 0]}}
  - {object: cylinder_large,  type: cylindrical, width: 0.09, X_OG: {translation: [0, 0, 0.10], rpy_deg: [180, 0, 0]}}
  # 4-6: side grasps on the cylinders ("parallel" ROIs: 4, growing along y)
  - {object: cylinder_small,  type: parallel, width: 0.09, X_OG: {translation: [0, 0, 0], rpy_deg: [90, 0, -90]}}
  - {object: cylinder_medium, type: parallel, width: 0.09, X_OG: {translation: [0, 0, 0], rpy_deg: [90, 0, -90]}}
  - {object: cylinder_large,  type: parallel, width: 0.09, X_OG: {translation: [0, 0, 0], rpy_deg: [90, 0, -90]}}
  # 7: top-down pinch across the box's 5 cm side ("pinch" ROIs: 6)
  - {object: box, type: pinch, width: 0.07, X_OG: {translation: [0, 0, 0.045], rpy_deg: [180, 0, 0]}}
