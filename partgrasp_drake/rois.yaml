# Default regions of interest (ROIs) for cutting part candidates, per grasp type.
# Every ROI is an axis-aligned box in the gripper frame G (origin between the
# finger pads, x closing, z approach palm -> object, y = z × x), given by its
# centre and half-extents in metres. The half-extent along x is bounded by the
# finger opening: it is clipped to width / 2 for each grasp, since the grasped
# part fits between the fingers (paper, Sec. III).
#
# The sets are shaped like the paper's proof of concept (Sec. V):
#  - cylindrical: 3 ROIs that grow perpendicular to the palm (along z), from the
#    rim a top-down grasp holds to deep along the object below it;
#  - parallel: 4 ROIs that grow along the palm (along y), from the band between
#    the pads of a side grasp to far along the grasped body;
#  - pinch: 6 ROIs, 2 lengths along the palm (y) by 3 depths along z.
format_version: 1
grasp_types:
  cylindrical:
    default_width: 0.10
    rois:
      - {name: cyl_z08, center: [0.0, 0.0, 0.00], half_extents: [0.055, 0.06, 0.04]}
      - {name: cyl_z14, center: [0.0, 0.0, 0.03], half_extents: [0.055, 0.06, 0.07]}
      - {name: cyl_z22, center: [0.0, 0.0, 0.07], half_extents: [0.055, 0.06, 0.11]}
  parallel:
    default_width: 0.09
    rois:
      - {name: par_y04, center: [0.0, 0.0, 0.0], half_extents: [0.055, 0.02, 0.05]}
      - {name: par_y08, center: [0.0, 0.0, 0.0], half_extents: [0.055, 0.04, 0.05]}
      - {name: par_y14, center: [0.0, 0.0, 0.0], half_extents: [0.055, 0.07, 0.05]}
      - {name: par_y22, center: [0.0, 0.0, 0.0], half_extents: [0.055, 0.11, 0.05]}
  pinch:
    default_width: 0.07
    rois:
      - {name: pin_y04_z05, center: [0.0, 0.0, -0.005], half_extents: [0.055, 0.02, 0.025]}
      - {name: pin_y04_z08, center: [0.0, 0.0, 0.010], half_extents: [0.055, 0.02, 0.040]}
      - {name: pin_y04_z14, center: [0.0, 0.0, 0.040], half_extents: [0.055, 0.02, 0.070]}
      - {name: pin_y10_z05, center: [0.0, 0.0, -0.005], half_extents: [0.055, 0.05, 0.025]}
      - {name: pin_y10_z08, center: [0.0, 0.0, 0.010], half_extents: [0.055, 0.05, 0.040]}
      - {name: pin_y10_z14, center: [0.0, 0.0, 0.040], half_extents: [0.055, 0.05, 0.070]}
