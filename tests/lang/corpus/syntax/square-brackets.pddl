(define (domain square-brackets)
  (:predicates [p ?x]))
