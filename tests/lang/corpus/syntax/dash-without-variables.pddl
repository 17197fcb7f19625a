(define (domain dash-without-variables)
  (:types block)
  (:predicates (p - block)))
