(define (domain type-error)
  (:requirements :strips :typing)
  (:types block table)
  (:predicates (on ?x - block ?y - block) (on-table ?x - block ?t - table))
  (:action put-down
    :parameters (?x - block ?t - table)
    :precondition (on ?x ?t)
    :effect (on-table ?x ?t)))
