(define (domain dash-without-type)
  (:requirements :typing)
  (:predicates (p ?x - )))
