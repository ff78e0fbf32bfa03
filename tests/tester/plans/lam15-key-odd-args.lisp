; odd number of keyword arguments
(defun f (&key a) a)
(let ((b (sym-bool 'b)))
  (when b (f :a)))
