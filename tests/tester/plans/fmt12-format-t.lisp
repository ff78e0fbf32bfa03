; (format t ...) returns nil
(let ((x (sym-int 'x 0 2)))
  (assert (null (format t "x=~a~%" x)) () "format t is nil"))
