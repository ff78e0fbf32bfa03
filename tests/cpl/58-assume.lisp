; expect: verified
(let ((x (sym-int 'x)) (y (sym-int 'y)))
  (assume (and (>= x 0) (<= x 4)))
  (assume (= y (* 2 x)))
  (assert (evenp y) () "y is even")
  (assert (<= y 8) () "y bounded"))
