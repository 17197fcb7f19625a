(define (domain equality-effect)
  (:requirements :equality)
  (:predicates (on ?x ?y))
  (:action a
    :parameters (?x ?y)
    :effect (and (on ?x ?y) (= ?x ?y))))
