"""Planning grasps on a point cloud, pure numpy: ``pipeline.GraspPlanner`` runs the
ordered stages of ``stages`` (observe, segment, unseen, propose, filter, refine, rank,
choose) with the settings of ``config.PlannerConfig``. ``generators`` propose grasps
(``matching`` fits the dictionary's prototypes; the geometric ones need no learning),
``filtering`` rejects collisions, ``contacts`` and ``ranking`` judge what holds;
``kernels`` holds the compiled inner loops."""
