; expect: violated
(let ((a (sym-int 'a 0 3)) (x 10))
  (incf x a)
  (decf x)
  (decf x 2)
  (assert (< x 10) () "incf decf"))
