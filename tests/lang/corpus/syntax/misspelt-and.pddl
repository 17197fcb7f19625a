(define (domain misspelt-and)
  (:predicates (p ?x) (q ?x))
  (:action a
    :parameters (?x)
    :effect (adn (p ?x) (q ?x))))
