(define (stream robot-handover)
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
    :inputs (?a ?o ?p ?g)
    :domain (and (arm ?a) (pose ?o ?p) (grasp ?o ?g))
    :outputs (?q ?t)
    :certified (and (conf ?a ?q) (traj ?t) (kin ?a ?o ?p ?g ?q ?t)))

  (:stream plan-free-motion
    :inputs (?a ?q1 ?q2)
    :domain (and (conf ?a ?q1) (conf ?a ?q2))
    :fluents (at-pose at-conf at-grasp)
    :outputs (?t)
    :certified (free-motion ?a ?q1 ?t ?q2))

  (:stream plan-holding-motion
    :inputs (?a ?q1 ?q2 ?o ?g)
    :domain (and (conf ?a ?q1) (conf ?a ?q2) (grasp ?o ?g))
    :fluents (at-pose at-conf at-grasp)
    :outputs (?t)
    :certified (holding-motion ?a ?q1 ?t ?q2 ?o ?g))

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

  (:function (distance ?a ?q1 ?q2) (and (conf ?a ?q1) (conf ?a ?q2)))
)
