; parallel let: the init form of y sees the OLD value of *x*
(defparameter *x* 1)
(defun get-x () *x*)
(let ((v (sym-int 'v 5 7)))
  (let ((*x* v) (y (get-x)))
    (assert (= y 1) () "let is parallel")
    (assert (= (get-x) v) () "inside")))
