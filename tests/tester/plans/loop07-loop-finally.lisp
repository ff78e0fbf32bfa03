; tester: unsupported
; loop finally (return ...)
(let ((n (sym-int 'n 0 3)) (s 0))
  (assert (= (loop for i from 1 to n do (incf s i) finally (return (* 2 s))) (* n (+ n 1))) () "finally"))
