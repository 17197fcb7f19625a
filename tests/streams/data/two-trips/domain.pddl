; A fluent-stream test: two boxes go from la to lb one at a time, so the plan makes the trip
; la -> lb twice, once with each box in the hand; the motion the planner assumes for that trip is
; one placeholder, used in two states that see the boxes in different places.
(define (domain two-trips)
  (:requirements :strips)
  (:predicates
    (conf ?q)
    (box ?o)
    (at-robot ?q)
    (box-at ?o ?q)
    (holding ?o)
    (hand-free)
    (motion ?q1 ?t ?q2))    ; certified by a fluent stream: ?t goes from ?q1 to ?q2 among the boxes standing
  (:action move
    :parameters (?q1 ?t ?q2)
    :precondition (and (at-robot ?q1) (motion ?q1 ?t ?q2))
    :effect (and (at-robot ?q2) (not (at-robot ?q1))))
  (:action pick
    :parameters (?o ?q)
    :precondition (and (box ?o) (at-robot ?q) (box-at ?o ?q) (hand-free))
    :effect (and (holding ?o) (not (box-at ?o ?q)) (not (hand-free))))
  (:action place
    :parameters (?o ?q)
    :precondition (and (at-robot ?q) (holding ?o))
    :effect (and (box-at ?o ?q) (hand-free) (not (holding ?o)))))
