; expect: violated
(defun check-range (x)
  (when (> x 2) (error "out of range"))
  x)
(let ((a (sym-int 'a 0 3)))
  (check-range a))
