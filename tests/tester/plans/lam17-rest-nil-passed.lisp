; &rest with nil elements and a violated assert about it
(defun f (&rest xs) (length xs))
(let ((b (sym-bool 'b)))
  (assert (= (f nil b nil) 2) () "three args, one may be nil"))
