(define (stream robot-rearrange)
  (:stream sample-pose
    :inputs (?o ?r)
    :domain (stackable ?o ?r)
    :outputs (?p)
    :certified (and (pose ?o ?p) (supported ?o ?p ?r)))

  (:stream sample-grasp
    :inputs (?o)
    :domain (graspable ?o)
    :outputs (?g)
    :certified (grasp ?o ?g))

  (:stream inverse-kinematics
    :inputs (?o ?p ?g)
    :domain (and (pose ?o ?p) (grasp ?o ?g))
    :outputs (?q ?t)
    :certified (and (conf ?q) (traj ?t) (kin ?o ?p ?g ?q ?t) (hand-conf ?o ?g ?q)))

  (:stream plan-free-motion
    :inputs (?q1 ?q2)
    :domain (and (conf ?q1) (conf ?q2))
    :fluents (at-pose)
    :outputs (?t)
    :certified (free-motion ?q1 ?t ?q2))

  (:stream plan-holding-motion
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

  (:stream test-supported
    :inputs (?o ?p ?r)
    :domain (and (pose ?o ?p) (stackable ?o ?r))
    :certified (supported ?o ?p ?r))

  (:function (distance ?q1 ?q2) (and (conf ?q1) (conf ?q2)))
)
