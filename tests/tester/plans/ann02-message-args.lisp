; tester: unsupported
; assert with places and format args (docs show only `()`)
(let ((x (sym-int 'x 0 3)))
  (assert (< x 3) (x) "x was ~a" x))
