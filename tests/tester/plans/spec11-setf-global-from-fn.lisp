; setf and setq of globals from functions, incf of a global
(defparameter *count* 0)
(defparameter *log* nil)
(defun note (x) (setf *log* (cons x *log*)) (incf *count*))
(let ((k (sym-int 'k 0 3)))
  (dotimes (i k) (note i))
  (assert (= *count* k) () "count")
  (assert (= (length *log*) k) () "log length")
  (assert (or (= k 0) (= (car *log*) (- k 1))) () "last first"))
