; The blocked case with the geometry left out: the task level a symbolic planner sees when
; objects are only names on surfaces. pick asks for what the robot domain's pick asks for
; minus everything the streams certify (a grasp, a configuration, an approach clear of the
; other objects), so nothing here can say that the obstacle is in the way.
(define (domain blocked-symbolic)
  (:requirements :strips)
  (:predicates
    (graspable ?o)
    (stackable ?o ?r)
    (on ?o ?r)
    (holding ?o)
    (hand-empty))

  (:action pick
    :parameters (?o ?r)
    :precondition (and (graspable ?o) (on ?o ?r) (hand-empty))
    :effect (and (holding ?o) (not (on ?o ?r)) (not (hand-empty))))

  (:action place
    :parameters (?o ?r)
    :precondition (and (holding ?o) (stackable ?o ?r))
    :effect (and (on ?o ?r) (hand-empty) (not (holding ?o)))))
