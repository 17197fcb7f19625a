(define (domain effect-after-close)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :effect (p ?x)
    :effect (not (p ?x))))
