; Clean and cook: tamp's robot pick-and-place domain (examples/kitchen) with two actions that
; change what an object is, not where: washing it in the sink and cooking it on the stove.
; Neither moves the arm, so they need no stream: the geometry is all in getting the object
; onto the right fixture, which the pick and place actions already plan.
(define (domain robot-clean-and-cook)
  (:requirements :strips :equality :negative-preconditions :existential-preconditions
                 :derived-predicates :action-costs)
  (:predicates
    ; given by the problem or certified by streams
    (graspable ?o)
    (stackable ?o ?r)              ; ?o may be put on surface ?r
    (sink ?r)
    (stove ?r)
    (pose ?o ?p)
    (grasp ?o ?g)
    (conf ?q)
    (traj ?t)
    (supported ?o ?p ?r)           ; ?o at ?p rests on ?r
    (kin ?o ?p ?g ?q ?t)           ; at ?q the hand is before ?o at ?p in grasp ?g; ?t reaches in
    (free-motion ?q1 ?t ?q2)       ; ?t takes the empty hand from ?q1 to ?q2
    (holding-motion ?q1 ?t ?q2 ?o ?g) ; ... carrying ?o in grasp ?g
    (cfree-pose-pose ?o ?p ?o2 ?p2)
    (cfree-approach-pose ?o ?p ?g ?o2 ?p2)
    (cfree-traj-pose ?t ?o2 ?p2)   ; the arm along ?t misses ?o2 at ?p2
    ; the state
    (at-pose ?o ?p)
    (at-grasp ?o ?g)
    (at-conf ?q)
    (hand-empty)
    (can-move)                     ; one motion between two hand actions
    (cleaned ?o)
    (cooked ?o)
    ; derived
    (on ?o ?r)
    (holding ?o)
    (unsafe-pose ?o ?p)
    (unsafe-approach ?o ?p ?g)
    (unsafe-traj ?t))
  (:functions (total-cost) - number
              (distance ?q1 ?q2) - number)

  ; can-move alternates motions with hand actions: without it the planner could chain motions
  ; and ask the motion streams for paths between every pair of configurations.
  (:action move-free
    :parameters (?q1 ?t ?q2)
    :precondition (and (free-motion ?q1 ?t ?q2) (at-conf ?q1) (hand-empty) (can-move))
    :effect (and (at-conf ?q2) (not (at-conf ?q1)) (not (can-move))
                 (increase (total-cost) (distance ?q1 ?q2))))

  (:action move-holding
    :parameters (?q1 ?t ?q2 ?o ?g)
    :precondition (and (holding-motion ?q1 ?t ?q2 ?o ?g) (at-conf ?q1) (at-grasp ?o ?g) (can-move))
    :effect (and (at-conf ?q2) (not (at-conf ?q1)) (not (can-move))
                 (increase (total-cost) (distance ?q1 ?q2))))

  (:action pick
    :parameters (?o ?p ?g ?q ?t)
    :precondition (and (kin ?o ?p ?g ?q ?t) (at-pose ?o ?p) (hand-empty) (at-conf ?q)
                       (not (unsafe-approach ?o ?p ?g)) (not (unsafe-traj ?t)))
    :effect (and (at-grasp ?o ?g) (can-move) (not (at-pose ?o ?p)) (not (hand-empty))
                 (increase (total-cost) 1)))

  (:action place
    :parameters (?o ?p ?g ?q ?t)
    :precondition (and (kin ?o ?p ?g ?q ?t) (at-grasp ?o ?g) (at-conf ?q)
                       (not (unsafe-pose ?o ?p)) (not (unsafe-approach ?o ?p ?g)) (not (unsafe-traj ?t)))
    :effect (and (at-pose ?o ?p) (hand-empty) (can-move) (not (at-grasp ?o ?g))
                 (increase (total-cost) 1)))

  ; Washing and cooking move nothing, so they need no stream. The free hand turns the tap or
  ; the knob right after it set the object down, before the arm moves on: hand-empty and can-move
  ; hold together only between a place and the next motion. So the plan has one order, with the
  ; motion home last, and never cooks while the hand is busy with something else.
  (:action clean
    :parameters (?o ?r)
    :precondition (and (sink ?r) (on ?o ?r) (hand-empty) (can-move))
    :effect (and (cleaned ?o) (increase (total-cost) 1)))

  ; Only what was washed goes on the fire.
  (:action cook
    :parameters (?o ?r)
    :precondition (and (stove ?r) (on ?o ?r) (cleaned ?o) (hand-empty) (can-move))
    :effect (and (cooked ?o) (increase (total-cost) 1)))

  (:derived (on ?o ?r)
    (exists (?p) (and (supported ?o ?p ?r) (at-pose ?o ?p))))

  (:derived (holding ?o)
    (exists (?g) (and (grasp ?o ?g) (at-grasp ?o ?g))))

  ; The three "unsafe" facts are derived rather than quantified over every object in the
  ; preconditions: the grounder then only builds them for the poses that are occupied now.
  (:derived (unsafe-pose ?o ?p)
    (exists (?o2 ?p2) (and (pose ?o ?p) (at-pose ?o2 ?p2) (not (= ?o ?o2))
                           (not (cfree-pose-pose ?o ?p ?o2 ?p2)))))

  (:derived (unsafe-approach ?o ?p ?g)
    (exists (?o2 ?p2) (and (pose ?o ?p) (grasp ?o ?g) (at-pose ?o2 ?p2) (not (= ?o ?o2))
                           (not (cfree-approach-pose ?o ?p ?g ?o2 ?p2)))))

  (:derived (unsafe-traj ?t)
    (exists (?o2 ?p2) (and (traj ?t) (at-pose ?o2 ?p2)
                           (not (cfree-traj-pose ?t ?o2 ?p2))))))
