(define (domain duplicate-action)
  (:requirements :strips)
  (:predicates (p ?x))
  (:action flip
    :parameters (?x)
    :effect (p ?x))
  (:action flip
    :parameters (?x)
    :effect (not (p ?x))))
