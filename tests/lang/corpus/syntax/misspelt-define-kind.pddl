(define (domian misspelt-define-kind)
  (:predicates (p ?x)))
