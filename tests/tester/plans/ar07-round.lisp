; tester: unsupported
; round is banker's rounding
(let ((x (sym-int 'x 0 4)))
  (assert (= (round (+ x 1/2)) (if (evenp x) x (+ x 1))) () "round half even"))
