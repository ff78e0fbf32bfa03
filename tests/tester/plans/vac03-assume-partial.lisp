; some paths pruned, one violating
(let ((x (sym-int 'x 0 5)) (y (sym-int 'y 0 5)))
  (assume (= (+ x y) 7))
  (assert (/= x 4) () "x is not 4"))
