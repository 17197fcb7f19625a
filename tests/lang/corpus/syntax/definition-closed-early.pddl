(define (domain definition-closed-early)
  (:predicates (p ?x)))
  (:action a :parameters (?x) :effect (p ?x)))
