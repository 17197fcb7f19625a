(define (stream lift)
  (:stream plan-lift
    :inputs (?b)
    :domain (block ?b)
    :fluents (on-table)
    :outputs (?t)
    :certified (lift-path ?b ?t))
  (:stream test-reachable
    :inputs (?b)
    :domain (block ?b)
    :fluents (on-table)
    :certified (reachable ?b)))
