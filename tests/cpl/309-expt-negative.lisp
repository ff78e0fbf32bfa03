; expect: violated
; A non-number to expt or round is a type error.
(let ((a (sym-int 'a 0 2)))
  (case a
    (1 (expt 'x 2))
    (2 (round 'y))))
