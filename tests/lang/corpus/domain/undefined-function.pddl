(define (domain undefined-function)
  (:requirements :strips :action-costs)
  (:predicates (at ?x))
  (:functions (total-cost) (distance ?a ?b))
  (:action go
    :parameters (?a ?b)
    :precondition (at ?a)
    :effect (and (at ?b) (not (at ?a)) (increase (total-cost) (dist ?a ?b)))))
