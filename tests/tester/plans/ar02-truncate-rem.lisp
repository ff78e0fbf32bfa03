; truncate/rem with negatives
(let ((x (sym-int 'x -6 6)) (y (sym-int 'y -3 3)))
  (assume (/= y 0))
  (assert (= x (+ (* (truncate x y) y) (rem x y))) () "truncate/rem identity")
  (assert (or (= (rem x y) 0) (eq (minusp (rem x y)) (minusp x))) () "rem has sign of dividend"))
