; setf returns the stored value; push returns the new list
(let ((x (sym-int 'x 0 3)) (l nil) (y 0))
  (assert (= (setf y (* x 2)) (* x 2)) () "setf value")
  (assert (equal (push x l) (list x)) () "push value")
  (assert (= (setf (car l) 4) 4) () "setf car value"))
