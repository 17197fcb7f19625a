(define (domain type-cycle)
  (:requirements :strips :typing)
  (:types truck - vehicle
          vehicle - truck)
  (:predicates (at ?v - vehicle))
  (:action a :parameters (?v - vehicle) :effect (at ?v)))
