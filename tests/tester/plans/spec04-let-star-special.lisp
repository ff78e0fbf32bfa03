; let* binding a special, then a lexical reading it through a function
(defparameter *x* 1)
(defun get-x () *x*)
(let ((v (sym-int 'v 0 3)))
  (let* ((*x* v) (y (get-x)))
    (assert (= y v) () "let* sees new special")))
