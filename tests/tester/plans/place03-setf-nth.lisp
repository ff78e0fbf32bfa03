; setf of nth with a concrete index, second and third
(let ((l (list 0 0 0 0)) (x (sym-int 'x 1 3)))
  (setf (nth 3 l) x)
  (setf (second l) (* 2 x))
  (setf (third l) 7)
  (assert (equal l (list 0 (* 2 x) 7 x)) () "nth second third"))
