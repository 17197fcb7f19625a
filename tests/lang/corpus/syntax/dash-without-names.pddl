(define (domain dash-without-names)
  (:types - thing)
  (:predicates (p ?x)))
