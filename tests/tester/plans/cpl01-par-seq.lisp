; par and seq run their branches; par side effects in textual order
(defparameter *log* nil)
(defun act (x) (push x *log*) x)
(let ((b (sym-bool 'b)))
  (cpl:top-level
    (cpl:seq (act 1) (act 2))
    (cpl:par (act 3) (when b (act 4))))
  (assert (equal *log* (if b '(4 3 2 1) '(3 2 1))) () "order"))
