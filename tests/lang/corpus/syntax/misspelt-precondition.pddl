(define (domain misspelt-precondition)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :precondtion (p ?x)
    :effect (not (p ?x))))
