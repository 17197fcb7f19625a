(define (domain misspelt-requirements)
  (:requirments :strips)
  (:predicates (p ?x)))
