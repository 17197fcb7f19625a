(define (domain robot-handover-direct)
  (:requirements
    :strips :equality :negative-preconditions :existential-preconditions :derived-predicates
    :action-costs)
  (:predicates
    (arm ?a)
    (team ?a ?b)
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
    (team-motion ?a ?qa1 ?qa2 ?b ?qb1 ?qb2 ?t)
    (meeting ?a ?qa ?b ?qb)
    (handover ?a ?b ?o ?ga ?gb ?qa ?qb ?h)
    (cfree-pose-pose ?o ?p ?o2 ?p2)
    (home ?a ?q)
    (at-pose ?o ?p)
    (at-grasp ?a ?o ?g)
    (at-conf ?a ?q)
    (hand-empty ?a)
    (on ?o ?r)
    (unsafe-pose ?o ?p)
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
      (not (other-away ?a)))
    :effect (and
      (at-conf ?a ?q2)
      (not (at-conf ?a ?q1))
      (increase (total-cost) (distance ?a ?q1 ?q2))))

  (:action move-holding
    :parameters (?a ?q1 ?t ?q2 ?o ?g)
    :precondition (and
      (holding-motion ?a ?q1 ?t ?q2 ?o ?g)
      (at-conf ?a ?q1)
      (at-grasp ?a ?o ?g)
      (not (other-away ?a)))
    :effect (and
      (at-conf ?a ?q2)
      (not (at-conf ?a ?q1))
      (increase (total-cost) (distance ?a ?q1 ?q2))))

  (:action move-together
    :parameters (?a ?qa1 ?qa2 ?b ?qb1 ?qb2 ?t)
    :precondition (and
      (team-motion ?a ?qa1 ?qa2 ?b ?qb1 ?qb2 ?t)
      (at-conf ?a ?qa1)
      (at-conf ?b ?qb1))
    :effect (and
      (not (at-conf ?a ?qa1))
      (not (at-conf ?b ?qb1))
      (at-conf ?a ?qa2)
      (at-conf ?b ?qb2)
      (increase (total-cost) (distance ?a ?qa1 ?qa2))
      (increase (total-cost) (distance ?b ?qb1 ?qb2))))

  (:action pick
    :parameters (?a ?o ?p ?g ?q ?t)
    :precondition (and
      (kin ?a ?o ?p ?g ?q ?t)
      (at-pose ?o ?p)
      (hand-empty ?a)
      (at-conf ?a ?q)
      (not (other-away ?a)))
    :effect (and
      (at-grasp ?a ?o ?g)
      (not (at-pose ?o ?p))
      (not (hand-empty ?a))
      (increase (total-cost) 1)))

  (:action hand-over
    :parameters (?a ?b ?o ?ga ?gb ?qa ?qb ?h)
    :precondition (and
      (handover ?a ?b ?o ?ga ?gb ?qa ?qb ?h)
      (at-grasp ?a ?o ?ga)
      (hand-empty ?b)
      (at-conf ?a ?qa)
      (at-conf ?b ?qb))
    :effect (and
      (at-grasp ?b ?o ?gb)
      (hand-empty ?a)
      (not (at-grasp ?a ?o ?ga))
      (not (hand-empty ?b))
      (increase (total-cost) 1)))

  (:action place
    :parameters (?a ?o ?p ?g ?q ?t ?r)
    :precondition (and
      (kin ?a ?o ?p ?g ?q ?t)
      (supported ?o ?p ?r)
      (at-grasp ?a ?o ?g)
      (at-conf ?a ?q)
      (not (unsafe-pose ?o ?p))
      (not (other-away ?a)))
    :effect (and
      (at-pose ?o ?p)
      (hand-empty ?a)
      (not (at-grasp ?a ?o ?g))
      (increase (total-cost) 1)))

  (:derived (on ?o ?r) (exists (?p) (and (supported ?o ?p ?r) (at-pose ?o ?p))))

  (:derived (unsafe-pose ?o ?p)
    (exists (?o2 ?p2)
      (and (pose ?o ?p) (at-pose ?o2 ?p2) (not (= ?o ?o2)) (not (cfree-pose-pose ?o ?p ?o2 ?p2)))))

  (:derived (away ?a) (exists (?q) (and (conf ?a ?q) (at-conf ?a ?q) (not (home ?a ?q)))))

  (:derived (other-away ?a) (exists (?b) (and (arm ?a) (arm ?b) (not (= ?a ?b)) (away ?b))))
)
