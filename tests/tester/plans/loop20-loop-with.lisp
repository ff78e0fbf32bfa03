; tester: unsupported
; loop with
(let ((n (sym-int 'n 0 3)))
  (assert (= (loop with s = 0 for i below n do (incf s) finally (return s)) n) () "with"))
