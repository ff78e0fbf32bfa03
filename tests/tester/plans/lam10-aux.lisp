; tester: unsupported
; &aux (documented as outside the subset)
(defun f (a &aux (b (* a a)))
  (+ a b))
(let ((x (sym-int 'x -2 2)))
  (assert (>= (f x) 0) () "a + a^2 >= 0"))
