(define (domain parameters-without-parens)
  (:predicates (p ?x))
  (:action a
    :parameters ?x
    :effect (p ?x)))
