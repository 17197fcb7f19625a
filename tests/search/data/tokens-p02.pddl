; Solvable: one job.
(define (problem one-job)
  (:domain tokens)
  (:objects j1 - job)
  (:init (token))
  (:goal (done j1)))
