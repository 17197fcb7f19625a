(define (domain unbound-variable)
  (:requirements :strips)
  (:predicates (clear ?x) (on ?x ?y))
  (:action unstack
    :parameters (?x)
    :precondition (and (on ?x ?y) (clear ?x))
    :effect (not (on ?x ?y))))
