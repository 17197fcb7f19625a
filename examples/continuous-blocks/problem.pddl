; "blocked": a must end in red, but b stands in red where a would fit, so b moves first.
; The values of q0, pa, pb, pc, grey and red are in streams.py (VALUES).
(define (problem blocked)
  (:domain continuous-blocks)
  (:objects a b c grey red q0 pa pb pc)
  (:init
    (block a) (block b) (block c)
    (region grey) (region red)
    (placeable a grey) (placeable b grey) (placeable c grey) (placeable a red)
    (pose a pa) (pose b pb) (pose c pc)
    (at-pose a pa) (at-pose b pb) (at-pose c pc)
    (conf q0) (at-conf q0) (hand-empty) (can-move)
    (= (handling-cost) 1)
    (= (total-cost) 0))
  (:goal (and (in a red) (at-conf q0)))
  (:metric minimize (total-cost)))
