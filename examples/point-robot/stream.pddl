(define (stream point-robot)
  (:stream sample-conf
    :inputs (?r)
    :domain (region ?r)
    :outputs (?q)
    :certified (and (conf ?q) (contained ?q ?r)))

  (:stream test-free-path
    :inputs (?q1 ?q2)
    :domain (and (conf ?q1) (conf ?q2))
    :certified (free-path ?q1 ?q2))

  (:function (path-length ?q1 ?q2) (and (conf ?q1) (conf ?q2)))
)
