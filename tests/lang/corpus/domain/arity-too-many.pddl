(define (domain arity-too-many)
  (:requirements :strips)
  (:predicates (clear ?x) (on ?x ?y))
  (:action unstack
    :parameters (?x ?y)
    :precondition (and (on ?x ?y) (clear ?x ?y))
    :effect (and (clear ?y) (not (on ?x ?y)))))
