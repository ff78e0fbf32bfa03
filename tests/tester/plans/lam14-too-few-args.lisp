; too few arguments
(defun f (a b &optional c) (list a b c))
(let ((b (sym-bool 'b)))
  (if b (f 1) (f 1 2)))
