(define (problem problem-without-domain)
  (:objects a b)
  (:init (p a))
  (:goal (p b)))
