; Clean and cook the celery, then bring the arm home. The celery starts on the table; the
; radish stands on the table too, beside the way from the sink to the stove: it need not move,
; but every motion and placement is checked against it where it stands.
(define (problem clean-and-cook)
  (:domain robot-clean-and-cook)
  (:objects celery radish table sink stove q0 p0-celery p0-radish)
  (:init
    (conf q0) (at-conf q0) (hand-empty) (can-move)
    (sink sink) (stove stove)
    (graspable celery) (graspable radish)
    ; the celery may only go into the sink and onto the stove: a place on the table would be
    ; one more sample-pose stream to try and is never needed
    (stackable celery sink) (stackable celery stove) (stackable radish table)
    (pose celery p0-celery) (at-pose celery p0-celery) (supported celery p0-celery table)
    (pose radish p0-radish) (at-pose radish p0-radish) (supported radish p0-radish table)
    (= (total-cost) 0))
  ; at-conf q0 is true at the start: the goal asks for it again after the work, so the last
  ; motion of the plan must bring the arm back
  (:goal (and (cooked celery) (at-conf q0)))
  (:metric minimize (total-cost)))
