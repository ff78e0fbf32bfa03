; setf nth of a global list from inside a function
(defparameter *grid* (list 0 0 0))
(defun mark (i) (setf (nth i *grid*) 1))
(let ((b (sym-bool 'b)))
  (mark 1)
  (when b (mark 2))
  (assert (equal *grid* (if b '(0 1 1) '(0 1 0))) () "marked"))
