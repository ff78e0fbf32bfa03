; tester: unsupported
; prog2 returns the second value
(let ((x (sym-int 'x 0 3)))
  (assert (= (prog2 1 x 3) x) () "prog2"))
