(define (domain unclosed-predicates)
  (:predicates (p ?x) (q ?x)
  (:action a
    :parameters (?x)
    :effect (p ?x)))
