; a path cut by a type error does not reach the later assert
(let ((x (sym-int 'x 0 2)))
  (when (= x 0) (car 7))
  (assert (> x 0) () "never fails after the cut"))
