; tester: unsupported
; loop named with return-from
(let ((k (sym-int 'k 0 3)))
  (assert (= (loop named outer for i from 0 do (when (= i k) (return-from outer i))) k) () "named"))
