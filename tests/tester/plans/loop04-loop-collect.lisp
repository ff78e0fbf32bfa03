; tester: unsupported
; loop collect
(let ((n (sym-int 'n 0 3)))
  (assert (= (length (loop for i from 1 to n collect i)) n) () "collect"))
