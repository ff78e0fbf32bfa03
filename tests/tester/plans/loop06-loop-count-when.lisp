; tester: unsupported
; loop count, when
(let ((n (sym-int 'n 0 5)))
  (assert (= (loop for i below n count (evenp i)) (floor (+ n 1) 2)) () "count"))
