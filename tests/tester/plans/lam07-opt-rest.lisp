; required, &optional and &rest together
(defun f (a &optional (b 2) &rest more)
  (list a b more))
(let ((x (sym-int 'x 0 2)))
  (assert (equal (f x) (list x 2 nil)) () "only a")
  (assert (equal (f x 7) (list x 7 nil)) () "a b")
  (assert (equal (f x 7 8 9) (list x 7 '(8 9))) () "a b rest"))
