; expect: violated
(let ((n (sym-int 'n 0 7)) (c 0))
  (loop for i from 0 below n by 2 do (incf c))
  (assert (<= c 3) () "every second"))
