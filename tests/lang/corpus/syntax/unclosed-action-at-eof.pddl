(define (domain unclosed-action)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :precondition (p ?x)
