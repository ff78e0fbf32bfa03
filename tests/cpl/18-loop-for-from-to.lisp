; expect: verified
(let ((n (sym-int 'n 0 4)) (s 0))
  (loop for i from 1 to n do (setq s (+ s i)))
  (assert (= (* 2 s) (* n (+ n 1))) () "gauss"))
