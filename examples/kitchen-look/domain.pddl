(define (domain robot-pick-place-look)
  (:requirements
    :strips :equality :negative-preconditions :existential-preconditions :derived-predicates
    :action-costs)
  (:predicates
    (graspable ?o)
    (stackable ?o ?r)
    (pose ?o ?p)
    (grasp ?o ?g)
    (conf ?q)
    (traj ?t)
    (supported ?o ?p ?r)
    (kin ?o ?p ?g ?q ?t)
    (free-motion ?q1 ?t ?q2)
    (holding-motion ?q1 ?t ?q2 ?o ?g)
    (cfree-pose-pose ?o ?p ?o2 ?p2)
    (cfree-approach-pose ?o ?p ?g ?o2 ?p2)
    (cfree-traj-pose ?t ?o2 ?p2)
    (at-pose ?o ?p)
    (at-grasp ?o ?g)
    (at-conf ?q)
    (hand-empty)
    (can-move)
    (on ?o ?r)
    (holding ?o)
    (unsafe-pose ?o ?p)
    (unsafe-approach ?o ?p ?g)
    (unsafe-traj ?t)
    (observed ?o ?p))
  (:functions
    (total-cost)
    (distance ?q1 ?q2))

  (:action move-free
    :parameters (?q1 ?t ?q2)
    :precondition (and (free-motion ?q1 ?t ?q2) (at-conf ?q1) (hand-empty) (can-move))
    :effect (and
      (at-conf ?q2)
      (not (at-conf ?q1))
      (not (can-move))
      (increase (total-cost) (distance ?q1 ?q2))))

  (:action move-holding
    :parameters (?q1 ?t ?q2 ?o ?g)
    :precondition (and (holding-motion ?q1 ?t ?q2 ?o ?g) (at-conf ?q1) (at-grasp ?o ?g) (can-move))
    :effect (and
      (at-conf ?q2)
      (not (at-conf ?q1))
      (not (can-move))
      (increase (total-cost) (distance ?q1 ?q2))))

  (:action look
    :parameters (?o ?p)
    :precondition (and (graspable ?o) (pose ?o ?p) (at-pose ?o ?p))
    :effect (and (observed ?o ?p) (increase (total-cost) 1)))

  (:action pick
    :parameters (?o ?p ?g ?q ?t)
    :precondition (and
      (kin ?o ?p ?g ?q ?t)
      (at-pose ?o ?p)
      (observed ?o ?p)
      (hand-empty)
      (at-conf ?q)
      (not (unsafe-approach ?o ?p ?g))
      (not (unsafe-traj ?t)))
    :effect (and
      (at-grasp ?o ?g)
      (can-move)
      (not (at-pose ?o ?p))
      (not (hand-empty))
      (increase (total-cost) 1)))

  (:action place
    :parameters (?o ?p ?g ?q ?t)
    :precondition (and
      (kin ?o ?p ?g ?q ?t)
      (at-grasp ?o ?g)
      (at-conf ?q)
      (not (unsafe-pose ?o ?p))
      (not (unsafe-approach ?o ?p ?g))
      (not (unsafe-traj ?t)))
    :effect (and
      (at-pose ?o ?p)
      (hand-empty)
      (can-move)
      (not (at-grasp ?o ?g))
      (increase (total-cost) 1)))

  (:derived (on ?o ?r) (exists (?p) (and (supported ?o ?p ?r) (at-pose ?o ?p))))

  (:derived (holding ?o) (exists (?g) (and (grasp ?o ?g) (at-grasp ?o ?g))))

  (:derived (unsafe-pose ?o ?p)
    (exists (?o2 ?p2)
      (and (pose ?o ?p) (at-pose ?o2 ?p2) (not (= ?o ?o2)) (not (cfree-pose-pose ?o ?p ?o2 ?p2)))))

  (:derived (unsafe-approach ?o ?p ?g)
    (exists (?o2 ?p2)
      (and
        (pose ?o ?p)
        (grasp ?o ?g)
        (at-pose ?o2 ?p2)
        (not (= ?o ?o2))
        (not (cfree-approach-pose ?o ?p ?g ?o2 ?p2)))))

  (:derived (unsafe-traj ?t)
    (exists (?o2 ?p2) (and (traj ?t) (at-pose ?o2 ?p2) (not (cfree-traj-pose ?t ?o2 ?p2)))))
)
