; return inside an inner dolist leaves only the inner loop
(let ((k (sym-int 'k 0 3)) (outer 0) (inner 0))
  (dotimes (i 3)
    (incf outer)
    (dolist (x (list 0 1 2 3))
      (when (= x k) (return))
      (incf inner)))
  (assert (= outer 3) () "outer ran fully")
  (assert (= inner (* 3 k)) () "inner cut"))
