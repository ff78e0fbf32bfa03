; exact ratio from integer division, = against a float of the same value
(let ((x (sym-int 'x 1 1)))
  (assert (= (/ 6 4) 3/2) () "ratio")
  (assert (= (/ (* 6 x) 4) 1.5) () "= ratio float")
  (assert (< (/ 1 3) 0.34) () "< ratio float"))
