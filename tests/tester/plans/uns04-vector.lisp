; tester: unsupported
; vectors and aref
(let ((v #(1 2 3)) (i (sym-int 'i 0 2)))
  (assert (= (aref v i) (+ i 1)) () "aref"))
