(define (domain hddl-task)
  (:predicates (p ?x))
  (:task deliver :parameters (?x)))
