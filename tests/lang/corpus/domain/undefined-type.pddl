(define (domain undefined-type)
  (:requirements :strips :typing)
  (:types block)
  (:predicates (on ?x - block ?y - block))
  (:action stack
    :parameters (?x - block ?y - blok)
    :effect (on ?x ?y)))
