; expect: verified
(defun h (&optional (v 0 v-given)) (if v-given (list v) nil))
(let ((x (sym-int 'x 0 2)))
  (assert (null (h)) () "not supplied")
  (assert (equal (h x) (list x)) () "supplied"))
