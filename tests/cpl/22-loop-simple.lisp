; expect: verified
(let ((n (sym-int 'n 0 3)) (i 0))
  (loop (when (>= i n) (return)) (incf i))
  (assert (= i n) () "simple loop"))
