(define (domain stray-paren-at-end)
  (:predicates (p ?x))
  (:action a :parameters (?x) :effect (p ?x))))
