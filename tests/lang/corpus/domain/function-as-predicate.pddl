(define (domain function-as-predicate)
  (:requirements :strips :action-costs)
  (:predicates (at ?x))
  (:functions (total-cost) (distance ?a ?b))
  (:action go
    :parameters (?a ?b)
    :precondition (and (at ?a) (distance ?a ?b))
    :effect (at ?b)))
