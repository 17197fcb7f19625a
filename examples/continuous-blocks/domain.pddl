(define (domain continuous-blocks)
  (:requirements
    :strips :equality :negative-preconditions :existential-preconditions :derived-predicates
    :action-costs)
  (:predicates
    (block ?b)
    (region ?r)
    (placeable ?b ?r)
    (pose ?b ?p)
    (grasp ?b ?g)
    (conf ?q)
    (traj ?t)
    (inside ?b ?p ?r)
    (kin ?b ?q ?p ?g)
    (motion ?q1 ?t ?q2)
    (cfree ?b1 ?p1 ?b2 ?p2)
    (traj-free ?t)
    (at-pose ?b ?p)
    (holding ?b ?g)
    (at-conf ?q)
    (hand-empty)
    (can-move)
    (in ?b ?r)
    (unsafe ?b ?p))
  (:functions
    (total-cost)
    (handling-cost)
    (distance ?q1 ?q2))

  (:action move
    :parameters (?q1 ?t ?q2)
    :precondition (and (motion ?q1 ?t ?q2) (at-conf ?q1) (can-move) (traj-free ?t))
    :effect (and
      (at-conf ?q2)
      (not (at-conf ?q1))
      (not (can-move))
      (increase (total-cost) (distance ?q1 ?q2))))

  (:action pick
    :parameters (?b ?p ?g ?q)
    :precondition (and (kin ?b ?q ?p ?g) (at-conf ?q) (at-pose ?b ?p) (hand-empty))
    :effect (and
      (holding ?b ?g)
      (can-move)
      (not (at-pose ?b ?p))
      (not (hand-empty))
      (increase (total-cost) (handling-cost))))

  (:action place
    :parameters (?b ?p ?g ?q)
    :precondition (and (kin ?b ?q ?p ?g) (at-conf ?q) (holding ?b ?g) (not (unsafe ?b ?p)))
    :effect (and
      (at-pose ?b ?p)
      (hand-empty)
      (can-move)
      (not (holding ?b ?g))
      (increase (total-cost) (handling-cost))))

  (:derived (in ?b ?r) (exists (?p) (and (inside ?b ?p ?r) (at-pose ?b ?p))))

  (:derived (unsafe ?b ?p)
    (exists (?b2 ?p2) (and (pose ?b ?p) (at-pose ?b2 ?p2) (not (cfree ?b ?p ?b2 ?p2)))))
)
