; several assertions violated on different paths, each reported once
(let ((x (sym-int 'x 0 4)))
  (assert (/= x 1) () "x /= 1")
  (assert (/= x 2) () "x /= 2")
  (when (= x 3) (error "x is ~a" x))
  (assert (/= x 4) () "x /= 4"))
