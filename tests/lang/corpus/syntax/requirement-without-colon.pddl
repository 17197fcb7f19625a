(define (domain requirement-without-colon)
  (:requirements :strips typing)
  (:predicates (p ?x)))
