(define (domain undefined-type-predicate)
  (:requirements :strips :typing)
  (:types block)
  (:predicates (on ?x - block ?y - (either block tabel)))
  (:action stack
    :parameters (?x - block ?y - block)
    :effect (on ?x ?y)))
