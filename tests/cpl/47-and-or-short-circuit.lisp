; expect: verified
(defparameter *calls* 0)
(defun touch () (incf *calls*) t)
(let ((b (sym-bool 'b)))
  (or b (touch))
  (and b (touch))
  (assert (= *calls* 1) () "exactly one side effect"))
