; exact rational arithmetic
(let ((x (sym-int 'x 1 5)))
  (assert (= (* (/ 1 x) x) 1) () "exact")
  (assert (= (+ 1/3 1/3 1/3) 1) () "thirds"))
