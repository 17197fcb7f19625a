(define (problem undefined-type-objects)
  (:domain blocks)
  (:objects a - block
            b - blocks)
  (:init (on-table a floor) (clear a) (hand-empty))
  (:goal (holding a)))
