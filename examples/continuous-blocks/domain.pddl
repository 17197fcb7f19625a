; Blocks on a line, moved by a gripper (tamp's own encoding of the continuous-tamp toy).
; Poses, grasps, configurations and trajectories are values the streams make; the domain
; only says how they fit together. Facts about them never change (the streams certify them),
; except traj-free, which a fluent stream certifies for the blocks' poses of the moment.
(define (domain continuous-blocks)
  (:requirements :strips :equality :negative-preconditions :existential-preconditions
                 :derived-predicates :action-costs)
  (:predicates
    ; given by the problem or certified by streams
    (block ?b)
    (region ?r)
    (placeable ?b ?r)
    (pose ?b ?p)
    (grasp ?b ?g)
    (conf ?q)
    (traj ?t)
    (inside ?b ?p ?r)            ; pose ?p of ?b lies in region ?r
    (kin ?b ?q ?p ?g)            ; at ?q, the gripper holds ?b at pose ?p with grasp ?g
    (motion ?q1 ?t ?q2)          ; ?t takes the gripper from ?q1 to ?q2
    (cfree ?b1 ?p1 ?b2 ?p2)      ; ?b1 at ?p1 does not overlap ?b2 at ?p2
    (traj-free ?t)               ; the gripper on ?t hits no block (where the blocks are now)
    ; the state
    (at-pose ?b ?p)
    (holding ?b ?g)
    (at-conf ?q)
    (hand-empty)
    (can-move)
    ; derived
    (in ?b ?r)
    (unsafe ?b ?p))              ; ?b at ?p would overlap a block standing somewhere
  (:functions (total-cost) - number
              (handling-cost) - number
              (distance ?q1 ?q2) - number)

  (:action move
    :parameters (?q1 ?t ?q2)
    :precondition (and (motion ?q1 ?t ?q2) (at-conf ?q1) (can-move) (traj-free ?t))
    :effect (and (at-conf ?q2) (not (at-conf ?q1)) (not (can-move))
                 (increase (total-cost) (distance ?q1 ?q2))))

  (:action pick
    :parameters (?b ?p ?g ?q)
    :precondition (and (kin ?b ?q ?p ?g) (at-conf ?q) (at-pose ?b ?p) (hand-empty))
    :effect (and (holding ?b ?g) (can-move) (not (at-pose ?b ?p)) (not (hand-empty))
                 (increase (total-cost) (handling-cost))))

  (:action place
    :parameters (?b ?p ?g ?q)
    :precondition (and (kin ?b ?q ?p ?g) (at-conf ?q) (holding ?b ?g) (not (unsafe ?b ?p)))
    :effect (and (at-pose ?b ?p) (hand-empty) (can-move) (not (holding ?b ?g))
                 (increase (total-cost) (handling-cost))))

  (:derived (in ?b ?r)
    (exists (?p) (and (inside ?b ?p ?r) (at-pose ?b ?p))))

  ; "every block standing somewhere is clear of ?b at ?p", as a derived predicate that names the
  ; pose first; the forall form grounds as small (tamp adds the action's static atoms to it)
  (:derived (unsafe ?b ?p)
    (exists (?b2 ?p2) (and (pose ?b ?p) (at-pose ?b2 ?p2) (not (cfree ?b ?p ?b2 ?p2))))))
