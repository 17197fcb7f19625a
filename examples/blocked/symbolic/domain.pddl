(define (domain blocked-symbolic)
  (:requirements :strips)
  (:predicates
    (graspable ?o)
    (stackable ?o ?r)
    (on ?o ?r)
    (holding ?o)
    (hand-empty))

  (:action pick
    :parameters (?o ?r)
    :precondition (and (graspable ?o) (on ?o ?r) (hand-empty))
    :effect (and (holding ?o) (not (on ?o ?r)) (not (hand-empty))))

  (:action place
    :parameters (?o ?r)
    :precondition (and (holding ?o) (stackable ?o ?r))
    :effect (and (on ?o ?r) (hand-empty) (not (holding ?o))))
)
