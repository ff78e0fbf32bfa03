; setf of car and first
(let ((l (list 1 2 3)) (x (sym-int 'x 0 3)))
  (setf (car l) x)
  (assert (equal l (list x 2 3)) () "car")
  (setf (first l) 9)
  (assert (= (car l) 9) () "first"))
