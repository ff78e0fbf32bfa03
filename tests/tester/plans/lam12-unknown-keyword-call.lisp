; calling with a keyword the function does not accept: a program-error (arity) on that path
(defun f (&key (a 1)) a)
(let ((x (sym-int 'x 0 3)))
  (if (= x 3)
      (f :b x)
      (assert (= (f :a x) x) () "a")))
