"""Learning a part dictionary from demonstrated grasps: ``demos`` (the demonstrations
file) -> ``parts`` (part candidates cut by gripper-centred ROIs, in G) ->
``dissimilarity`` (the paper's distance between parts) -> ``clustering`` (Gram matrix,
kernel PCA, normalized cuts) -> ``dictionary`` (each cluster's medoid, a prototype, with
its grasp). ``learning.PartDictionaryLearner`` runs the chain; ``features`` and
``descriptors`` are the scale-robust alternative distance (FPFH and moments)."""
