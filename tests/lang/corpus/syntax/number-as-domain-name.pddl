(define (domain 42)
  (:predicates (p ?x)))
