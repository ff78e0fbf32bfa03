; tester: unsupported
; values and nth-value
(let ((x (sym-int 'x 0 5)))
  (assert (= (nth-value 1 (floor x 2)) (mod x 2)) () "nth-value")
  (assert (= (values x 9) x) () "primary value"))
