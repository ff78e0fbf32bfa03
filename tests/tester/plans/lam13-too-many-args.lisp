; too many arguments, only on one path
(defun f (a b) (+ a b))
(let ((x (sym-int 'x 0 3)))
  (when (> x 2)
    (f x x x))
  (assert (< (f x 1) 10) () "small"))
