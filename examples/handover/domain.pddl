(define (domain robot-handover)
  (:requirements
    :strips :equality :negative-preconditions :existential-preconditions :derived-predicates
    :action-costs)
  (:predicates
    (arm ?a)
    (graspable ?o)
    (stackable ?o ?r)
    (pose ?o ?p)
    (grasp ?o ?g)
    (conf ?a ?q)
    (traj ?t)
    (supported ?o ?p ?r)
    (kin ?a ?o ?p ?g ?q ?t)
    (free-motion ?a ?q1 ?t ?q2)
    (holding-motion ?a ?q1 ?t ?q2 ?o ?g)
    (cfree-pose-pose ?o ?p ?o2 ?p2)
    (cfree-approach-pose ?o ?p ?g ?o2 ?p2)
    (cfree-traj-pose ?t ?o2 ?p2)
    (home ?a ?q)
    (at-pose ?o ?p)
    (at-grasp ?a ?o ?g)
    (at-conf ?a ?q)
    (hand-empty ?a)
    (can-move ?a)
    (on ?o ?r)
    (holding ?a ?o)
    (unsafe-pose ?o ?p)
    (unsafe-approach ?o ?p ?g)
    (unsafe-traj ?t)
    (away ?a)
    (other-away ?a))
  (:functions
    (total-cost)
    (distance ?a ?q1 ?q2))

  (:action move-free
    :parameters (?a ?q1 ?t ?q2)
    :precondition (and
      (free-motion ?a ?q1 ?t ?q2)
      (at-conf ?a ?q1)
      (hand-empty ?a)
      (can-move ?a)
      (not (other-away ?a)))
    :effect (and
      (at-conf ?a ?q2)
      (not (at-conf ?a ?q1))
      (not (can-move ?a))
      (increase (total-cost) (distance ?a ?q1 ?q2))))

  (:action move-holding
    :parameters (?a ?q1 ?t ?q2 ?o ?g)
    :precondition (and
      (holding-motion ?a ?q1 ?t ?q2 ?o ?g)
      (at-conf ?a ?q1)
      (at-grasp ?a ?o ?g)
      (can-move ?a)
      (not (other-away ?a)))
    :effect (and
      (at-conf ?a ?q2)
      (not (at-conf ?a ?q1))
      (not (can-move ?a))
      (increase (total-cost) (distance ?a ?q1 ?q2))))

  (:action pick
    :parameters (?a ?o ?p ?g ?q ?t)
    :precondition (and
      (kin ?a ?o ?p ?g ?q ?t)
      (at-pose ?o ?p)
      (hand-empty ?a)
      (at-conf ?a ?q)
      (not (unsafe-approach ?o ?p ?g))
      (not (unsafe-traj ?t))
      (not (other-away ?a)))
    :effect (and
      (at-grasp ?a ?o ?g)
      (can-move ?a)
      (not (at-pose ?o ?p))
      (not (hand-empty ?a))
      (increase (total-cost) 1)))

  (:action place
    :parameters (?a ?o ?p ?g ?q ?t ?r)
    :precondition (and
      (kin ?a ?o ?p ?g ?q ?t)
      (supported ?o ?p ?r)
      (at-grasp ?a ?o ?g)
      (at-conf ?a ?q)
      (not (unsafe-pose ?o ?p))
      (not (unsafe-approach ?o ?p ?g))
      (not (unsafe-traj ?t))
      (not (other-away ?a)))
    :effect (and
      (at-pose ?o ?p)
      (hand-empty ?a)
      (can-move ?a)
      (not (at-grasp ?a ?o ?g))
      (increase (total-cost) 1)))

  (:derived (on ?o ?r) (exists (?p) (and (supported ?o ?p ?r) (at-pose ?o ?p))))

  (:derived (holding ?a ?o) (exists (?g) (and (grasp ?o ?g) (at-grasp ?a ?o ?g))))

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

  (:derived (away ?a) (exists (?q) (and (conf ?a ?q) (at-conf ?a ?q) (not (home ?a ?q)))))

  (:derived (other-away ?a) (exists (?b) (and (arm ?a) (arm ?b) (not (= ?a ?b)) (away ?b))))
)
