(define (domain number-as-action-name)
  (:predicates (p ?x))
  (:action 7 :parameters (?x) :effect (p ?x)))
