"""partgrasp_drake: grasp novel objects by the parts they share with demonstrated ones.

Learn a small dictionary of grasp-predicting object parts from a handful of
demonstrated grasps (Detry et al., "Generalizing Grasps Across Partly Similar
Objects"), then grasp never-seen objects from one simulated depth snapshot in
Drake.
"""

__version__ = "0.1.0"
