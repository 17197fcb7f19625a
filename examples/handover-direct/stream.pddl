(define (stream robot-handover-direct)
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

  (:stream plan-handover
    :inputs (?a ?b ?o ?ga)
    :domain (and (team ?a ?b) (grasp ?o ?ga))
    :outputs (?gb ?qa ?qb ?h)
    :certified (and
      (grasp ?o ?gb)
      (conf ?a ?qa)
      (conf ?b ?qb)
      (meeting ?a ?qa ?b ?qb)
      (handover ?a ?b ?o ?ga ?gb ?qa ?qb ?h)))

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

  (:stream plan-meeting
    :inputs (?a ?qa1 ?qa2 ?b ?qb1 ?qb2)
    :domain (and (conf ?a ?qa1) (conf ?b ?qb1) (meeting ?a ?qa2 ?b ?qb2))
    :fluents (at-pose at-grasp)
    :outputs (?t)
    :certified (team-motion ?a ?qa1 ?qa2 ?b ?qb1 ?qb2 ?t))

  (:stream plan-parting
    :inputs (?a ?qa1 ?qa2 ?b ?qb1 ?qb2)
    :domain (and (meeting ?a ?qa1 ?b ?qb1) (home ?a ?qa2) (conf ?b ?qb2))
    :fluents (at-pose at-grasp)
    :outputs (?t)
    :certified (team-motion ?a ?qa1 ?qa2 ?b ?qb1 ?qb2 ?t))

  (:stream test-cfree-pose-pose
    :inputs (?o ?p ?o2 ?p2)
    :domain (and (pose ?o ?p) (pose ?o2 ?p2))
    :certified (cfree-pose-pose ?o ?p ?o2 ?p2))

  (:function (distance ?a ?q1 ?q2) (and (conf ?a ?q1) (conf ?a ?q2)))
)
