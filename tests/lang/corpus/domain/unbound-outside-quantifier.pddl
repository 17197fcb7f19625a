(define (domain unbound-outside-quantifier)
  (:requirements :strips :universal-preconditions)
  (:predicates (clear ?x) (on ?x ?y))
  (:action clear-all
    :parameters (?x)
    :precondition (and (forall (?y) (clear ?y))
                       (on ?x ?y))
    :effect (clear ?x)))
