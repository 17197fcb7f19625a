(define (domain duplicate-parameter)
  (:requirements :strips)
  (:predicates (on ?x ?y))
  (:action stack
    :parameters (?x ?y ?x)
    :effect (on ?x ?y)))
