; push/pop on a global from a function; pop of empty is nil
(defparameter *stack* nil)
(defun save (x) (push x *stack*))
(let ((x (sym-int 'x 0 3)))
  (save x) (save (+ x 1))
  (assert (= (pop *stack*) (+ x 1)) () "lifo")
  (assert (= (pop *stack*) x) () "second")
  (assert (null (pop *stack*)) () "empty pop is nil")
  (assert (null *stack*) () "empty"))
