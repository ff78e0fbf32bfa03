; tester: unsupported
; loop sum
(let ((n (sym-int 'n 0 4)))
  (assert (= (loop for i from 1 to n sum i) (/ (* n (+ n 1)) 2)) () "sum"))
