; a special bound as an &optional parameter with a default
(defparameter *depth* 0)
(defun depth () *depth*)
(defun f (&optional (*depth* (+ *depth* 1))) (depth))
(let ((d (sym-int 'd 3 5)))
  (assert (= (f) 1) () "default from global")
  (assert (= (f d) d) () "given")
  (assert (= (depth) 0) () "restored"))
