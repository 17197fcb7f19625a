; From the lower left corner of a 10 x 10 room, past a wall, into the lower right corner.
; The values of q0, room and goal (and the obstacles) are in streams.py.
(define (problem around-the-wall)
  (:domain point-robot)
  (:objects q0 room goal)
  (:init (conf q0) (at-conf q0) (region room) (region goal) (= (total-cost) 0))
  (:goal (in goal))
  (:metric minimize (total-cost)))
