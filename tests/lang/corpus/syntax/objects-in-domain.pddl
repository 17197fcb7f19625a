(define (domain objects-in-domain)
  (:predicates (p ?x))
  (:objects a b))
