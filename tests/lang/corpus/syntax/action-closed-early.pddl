(define (domain action-closed-early)
  (:predicates (p ?x))
  (:action a
    :parameters (?x))
    :effect (p ?x))
