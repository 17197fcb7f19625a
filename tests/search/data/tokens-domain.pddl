; Two jobs, one token, and each job uses the token up: unsolvable, though the delete
; relaxation is solvable (so only an exhaustive search can tell).
(define (domain tokens)
  (:requirements :strips :typing)
  (:types job)
  (:predicates (token) (done ?j - job))
  (:action do
    :parameters (?j - job)
    :precondition (token)
    :effect (and (done ?j) (not (token)))))
