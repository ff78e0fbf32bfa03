; a sym in a defparameter's value
(defparameter *goal* (sym-int 'goal 0 4))
(defun reached-p (x) (= x *goal*))
(let ((steps 0))
  (loop until (reached-p steps) do (incf steps))
  (assert (< steps 4) () "reached in fewer than 4 steps"))
