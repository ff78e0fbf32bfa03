; &rest together with &key: the rest list holds the keyword arguments
(defun f (&rest all &key (a 0) (b 0))
  (list (length all) a b))
(let ((x (sym-int 'x 0 2)))
  (assert (equal (f :b x) (list 2 0 x)) () "rest sees keys")
  (assert (equal (f) '(0 0 0)) () "empty"))
