This is not PDDL at all.
(define (domain text-garbage))
