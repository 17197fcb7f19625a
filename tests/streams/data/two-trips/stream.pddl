(define (stream two-trips)
  (:stream plan-motion
    :inputs (?q1 ?q2)
    :domain (and (conf ?q1) (conf ?q2))
    :fluents (box-at)
    :outputs (?t)
    :certified (motion ?q1 ?t ?q2)))
