; expect: violated
(let ((a (sym-int 'a -2 2)) (b (sym-int 'b -2 2)) (neg 0))
  (dolist (x (list a b 1))
    (when (minusp x) (incf neg)))
  (assert (< neg 2) () "at most one negative"))
