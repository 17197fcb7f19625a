(define (domain preference)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :precondition (preference p1 (p ?x))
    :effect (not (p ?x))))
