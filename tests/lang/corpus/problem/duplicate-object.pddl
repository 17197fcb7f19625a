(define (problem duplicate-object)
  (:domain blocks)
  (:objects a b - block
            a - table)
  (:init (on-table b floor) (clear b) (hand-empty))
  (:goal (holding b)))
