; repeat with a symbolic count; loop for with below and by
(let ((n (sym-int 'n -1 3)) (c 0) (d 0))
  (loop repeat n do (incf c))
  (loop for i from 0 below 7 by 3 do (incf d))
  (assert (= c (max n 0)) () "repeat")
  (assert (= d 3) () "below by"))
