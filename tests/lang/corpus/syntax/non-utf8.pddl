(define (domain latin1)
  ; café
  (:predicates (p ?x)))
