; tester: unsupported
; multiple-value-bind on floor's two values
(let ((x (sym-int 'x -5 5)))
  (multiple-value-bind (q r) (floor x 3)
    (assert (= x (+ (* 3 q) r)) () "q r")
    (assert (<= 0 r 2) () "r in range")))
