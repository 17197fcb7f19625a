(define (domain bom) (:predicates (p ?x) ]))
