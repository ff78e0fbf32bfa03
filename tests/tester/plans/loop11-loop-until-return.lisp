; simple loop with return of a value
(let ((k (sym-int 'k 1 5)) (i 0))
  (assert (= (loop (incf i) (when (>= i k) (return (* i 10)))) (* k 10)) () "return value"))
