(define (domain constraints)
  (:predicates (p ?x))
  (:constraints (always (p a))))
