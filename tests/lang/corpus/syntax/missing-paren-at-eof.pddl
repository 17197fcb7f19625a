(define (domain missing-paren)
  (:requirements :strips)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :effect (p ?x))
