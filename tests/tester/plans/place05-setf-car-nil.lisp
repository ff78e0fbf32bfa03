; setf of car of nil: type error
(let ((l nil) (b (sym-bool 'b)))
  (when b (setf (car l) 1))
  l)
