(define (domain or-in-effect)
  (:predicates (p ?x) (q ?x))
  (:action a
    :parameters (?x)
    :effect (or (p ?x) (q ?x))))
