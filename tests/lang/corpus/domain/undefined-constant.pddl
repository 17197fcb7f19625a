(define (domain undefined-constant)
  (:requirements :strips :typing)
  (:types block)
  (:constants table - block)
  (:predicates (on ?x - block ?y - block))
  (:action put-down
    :parameters (?x - block)
    :effect (on ?x tabel)))
