"""Facts about the world the learner and the planner share: object models (``objects``,
``object_sets``), where our Drake models are (``models``), the gripper's geometry
(``gripper``, ``gripper_sdf``), rigid transforms in monogram notation (``transforms``)
and the motion that executes a grasp (``schedule``)."""
