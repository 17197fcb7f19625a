; The blocked case: the target stands on the table with the obstacle 8 mm in front of its broad
; face (scene.json), and must go to the counter. The goal says nothing about the obstacle: it
; may end anywhere on the table, so moving it is a means the planner has to find, not an end.
(define (problem blocked)
  (:domain robot-pick-place)
  (:objects target obstacle table counter q0 p0-target p0-obstacle)
  (:init
    (conf q0) (at-conf q0) (hand-empty) (can-move)
    (graspable target) (graspable obstacle)
    ; each object gets only the places it needs: a stackable fact is a sample-pose stream, and
    ; every stream the planner may call is one more branch to try before the right one
    (stackable target counter) (stackable obstacle table)
    (pose target p0-target) (at-pose target p0-target) (supported target p0-target table)
    (pose obstacle p0-obstacle) (at-pose obstacle p0-obstacle) (supported obstacle p0-obstacle table)
    (= (total-cost) 0))
  (:goal (on target counter))
  (:metric minimize (total-cost)))
