(define (domain arity-too-few)
  (:requirements :strips)
  (:predicates (clear ?x) (on ?x ?y))
  (:action unstack
    :parameters (?x ?y)
    :precondition (and (on ?x ?y) (clear ?x))
    :effect (and (clear ?y) (not (on ?x)))))
