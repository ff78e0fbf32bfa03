; loop for from a to b where a > b runs zero times; the loop returns nil
(let ((a (sym-int 'a 0 4)) (c 0))
  (assert (null (loop for i from a to 2 do (incf c))) () "loop returns nil")
  (assert (= c (max 0 (- 3 a))) () "iterations"))
