; The seed's pick-and-place as a robot problem: the cup stands on the table, the plate on the
; counter; swap them. The names are scene.json's: q0 is the arm's start configuration and
; p0-cup, p0-plate the objects' start poses.
(define (problem kitchen)
  (:domain robot-pick-place)
  (:objects cup plate table counter q0 p0-cup p0-plate)
  (:init
    (conf q0) (at-conf q0) (hand-empty) (can-move)
    (graspable cup) (graspable plate)
    (stackable cup table) (stackable cup counter)
    (stackable plate table) (stackable plate counter)
    (pose cup p0-cup) (at-pose cup p0-cup) (supported cup p0-cup table)
    (pose plate p0-plate) (at-pose plate p0-plate) (supported plate p0-plate counter)
    (= (total-cost) 0))
  (:goal (and (on cup counter) (on plate table)))
  (:metric minimize (total-cost)))
