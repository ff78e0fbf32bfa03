; a defparameter read by a function; the default run only
(defparameter *limit* 3)
(defun ok-p (x) (< x *limit*))
(let ((x (sym-int 'x 0 3)))
  (assert (ok-p x) () "under limit"))
