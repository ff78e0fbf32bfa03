; expect: verified
(let ((n (sym-int 'n 0 3)) (c 0))
  (assert (= (dotimes (i n c) (incf c)) n) () "result form"))
