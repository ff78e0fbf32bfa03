; tester: unsupported
; ceiling and expt
(let ((x (sym-int 'x 1 4)))
  (assert (= (ceiling x 2) (floor (+ x 1) 2)) () "ceiling")
  (assert (= (expt 2 x) (* 2 (expt 2 (- x 1)))) () "expt"))
(assert (integerp (/ 4 2)) () "integerp")
