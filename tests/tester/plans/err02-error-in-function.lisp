; error raised two calls deep, with a ratio argument
(defun inner (x) (when (> x 1) (error "ratio ~a" (/ 1 x))) x)
(defun outer (x) (inner (+ x 1)))
(let ((x (sym-int 'x 0 2)))
  (outer x))
