; (car 5): type error
(let ((x (sym-int 'x 0 3)))
  (when (= x 3) (car x)))
