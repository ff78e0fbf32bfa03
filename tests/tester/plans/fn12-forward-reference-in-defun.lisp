; a defun may call a function defined later, as long as it is called after both exist
(defun g (x) (h x))
(defun h (x) (* 2 x))
(let ((x (sym-int 'x 0 3)))
  (assert (= (g x) (* 2 x)) () "forward reference"))
