(define (stream continuous-blocks)
  (:stream sample-placement
    :inputs (?b ?r)
    :domain (placeable ?b ?r)
    :outputs (?p)
    :certified (and (pose ?b ?p) (inside ?b ?p ?r)))

  (:stream sample-grasp
    :inputs (?b)
    :domain (block ?b)
    :outputs (?g)
    :certified (grasp ?b ?g))

  (:stream inverse-kinematics
    :inputs (?b ?p ?g)
    :domain (and (pose ?b ?p) (grasp ?b ?g))
    :outputs (?q)
    :certified (and (conf ?q) (kin ?b ?q ?p ?g)))

  (:stream plan-motion
    :inputs (?q1 ?q2)
    :domain (and (conf ?q1) (conf ?q2))
    :outputs (?t)
    :certified (and (traj ?t) (motion ?q1 ?t ?q2)))

  (:stream test-cfree
    :inputs (?b1 ?p1 ?b2 ?p2)
    :domain (and (pose ?b1 ?p1) (pose ?b2 ?p2))
    :certified (cfree ?b1 ?p1 ?b2 ?p2))

  (:stream test-region
    :inputs (?b ?p ?r)
    :domain (and (pose ?b ?p) (placeable ?b ?r))
    :certified (inside ?b ?p ?r))

  (:stream test-traj-free
    :inputs (?t)
    :domain (traj ?t)
    :fluents (at-pose)
    :certified (traj-free ?t))

  (:function (distance ?q1 ?q2) (and (conf ?q1) (conf ?q2)))
)
