; examples/blocked/problem.pddl at the task level: the same objects, places and goal; the poses
; p0-target and p0-obstacle become (on ... table), which is all a name-level state can say.
(define (problem blocked-symbolic)
  (:domain blocked-symbolic)
  (:objects target obstacle table counter)
  (:init
    (hand-empty)
    (graspable target) (graspable obstacle)
    (stackable target counter) (stackable obstacle table)
    (on target table) (on obstacle table))
  (:goal (on target counter)))
