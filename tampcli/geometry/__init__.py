"""Geometry for robot TAMP: scenes, pybullet worlds, geometric streams, OMPL motions, trajectories.

It knows nothing of the symbolic planners; tampcli.streams calls its streams like any others.

    scene_file   read a scene file (docs/scene-format.md) into a Scene, with located errors
    scene        the Scene: robot, fixed and movable bodies, surfaces, regions (immutable)
    robots       defaults for the robots pybullet_data ships (Panda, KUKA iiwa)
    poses        rigid transforms
    world        a pybullet world built from a scene: joints, configurations, held objects
    collision    the fast validity check, named contacts, object-pose tests
    grasps       top and side grasps of boxes and cylinders
    placements   stable placements on surfaces and in regions
    ik           verified inverse kinematics from several seeds
    paths        straight joint-space segments at a resolution, shortcutting
    motion       OMPL motion planning, every geometric planner of the bindings by name, and the optimisers
    optimise     trajectory optimisation: CHOMP, STOMP, TrajOpt over one cost model (docs/motion.md)
    approach     the pre-grasp <-> grasp motion of a pick or a place
    trajectory   time parameterisation under velocity and acceleration limits (trapezoid, time-optimal)
    topp         TOPP-RA: the time-optimal timing along a spline through the waypoints
    checks       trajectory collision checks (for streams and tamp validate), reachability
    team         several arms at once: their product joint space, its validity check, their motion
    team_motion  the planner of several arms at once (OMPL in the product space)
    handover     a direct handover: one hand takes an object from the other
    streams      the PDDLStream streams over a scene (sample-pose, inverse-kinematics, ...)

pybullet and OMPL are imported only when a world or a planner is made, so reading and
checking a scene file needs neither.
"""
