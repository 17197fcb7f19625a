(define (domain unknown-predicate-effect)
  (:requirements :strips)
  (:predicates (clear ?x) (on ?x ?y) (holding ?x))
  (:action unstack
    :parameters (?x ?y)
    :precondition (and (on ?x ?y) (clear ?x))
    :effect (and (holdin ?x) (clear ?y) (not (on ?x ?y)))))
