(define (domain precondition-after-effect)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :effect (p ?x)
    :precondition (not (p ?x))))
