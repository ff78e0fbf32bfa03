; expect: violated
(let ((n (sym-int 'n 0 3)) (c 0))
  (loop repeat n do (incf c 2))
  (assert (< c 6) () "repeat count"))
