(define (domain unknown-predicate)
  (:requirements :strips)
  (:predicates (clear ?x) (on ?x ?y) (holding ?x))
  (:action unstack
    :parameters (?x ?y)
    :precondition (and (on ?x ?y) (clear ?x) (arm-empty))
    :effect (and (holding ?x) (clear ?y) (not (on ?x ?y)))))
