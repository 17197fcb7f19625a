; The geometric streams of tamp's robot domain (examples/kitchen/stream.pddl), for the generated
; rearrangement scenes; their code is tampcli.geometry.streams, bound to each scene.json by the
; streams.py generate.py writes. One difference: inverse-kinematics also certifies (hand-conf ?o
; ?g ?q), and a holding motion is asked for only between two configurations that hold the same
; object in the same grasp. The robot can be at nothing else while it holds ?o in ?g (it picked
; it there, or will place it there), so no plan loses a motion; but with n objects the
; optimistic closure no longer pairs every configuration with every other and every grasp.
(define (stream robot-rearrange)
  (:stream sample-pose                 ; a stable pose of ?o on ?r, clear of the fixed bodies
    :inputs (?o ?r)
    :domain (stackable ?o ?r)
    :outputs (?p)
    :certified (and (pose ?o ?p) (supported ?o ?p ?r)))

  (:stream sample-grasp                ; top and side grasps that fit the gripper
    :inputs (?o)
    :domain (graspable ?o)
    :outputs (?g)
    :certified (grasp ?o ?g))

  (:stream inverse-kinematics          ; the pre-grasp configuration and the straight reach down
    :inputs (?o ?p ?g)
    :domain (and (pose ?o ?p) (grasp ?o ?g))
    :outputs (?q ?t)
    :certified (and (conf ?q) (traj ?t) (kin ?o ?p ?g ?q ?t) (hand-conf ?o ?g ?q)))

  (:stream plan-free-motion            ; OMPL, around the objects where they stand
    :inputs (?q1 ?q2)
    :domain (and (conf ?q1) (conf ?q2))
    :fluents (at-pose)
    :outputs (?t)
    :certified (free-motion ?q1 ?t ?q2))

  (:stream plan-holding-motion         ; OMPL, the object attached to the hand
    :inputs (?q1 ?q2 ?o ?g)
    :domain (and (hand-conf ?o ?g ?q1) (hand-conf ?o ?g ?q2))
    :fluents (at-pose)
    :outputs (?t)
    :certified (holding-motion ?q1 ?t ?q2 ?o ?g))

  (:stream test-cfree-pose-pose
    :inputs (?o ?p ?o2 ?p2)
    :domain (and (pose ?o ?p) (pose ?o2 ?p2))
    :certified (cfree-pose-pose ?o ?p ?o2 ?p2))

  (:stream test-cfree-approach-pose
    :inputs (?o ?p ?g ?o2 ?p2)
    :domain (and (pose ?o ?p) (grasp ?o ?g) (pose ?o2 ?p2))
    :certified (cfree-approach-pose ?o ?p ?g ?o2 ?p2))

  (:stream test-cfree-traj-pose
    :inputs (?t ?o2 ?p2)
    :domain (and (traj ?t) (pose ?o2 ?p2))
    :certified (cfree-traj-pose ?t ?o2 ?p2))

  (:function (distance ?q1 ?q2)
    (and (conf ?q1) (conf ?q2))))
