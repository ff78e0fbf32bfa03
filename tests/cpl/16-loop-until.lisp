; expect: verified
(let ((n (sym-int 'n 1 5)) (i 0))
  (loop until (>= i n) do (incf i))
  (assert (= i n) () "counted to n"))
