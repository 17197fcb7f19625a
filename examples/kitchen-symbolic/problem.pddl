; The seed example: the cup goes to the counter, the plate to the table.
; The plate starts on the counter, so it must be moved first.
(define (problem kitchen-swap)
  (:domain kitchen)
  (:objects
    mug - cup
    dish - plate
    table counter shelf - surface)
  (:init
    (on mug table)
    (on dish counter)
    (clear shelf)
    (hand-empty))
  (:goal (and (on mug counter) (on dish table))))
