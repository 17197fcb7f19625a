(define (domain déjà)
  (:predicates (p ?x)))
