; incf/decf with deltas and on car / nth places
(let ((x (sym-int 'x -2 2)) (l (list 10 20)))
  (incf x 5)
  (decf x 2)
  (incf (car l))
  (decf (nth 1 l) x)
  (assert (equal l (list 11 (- 20 x))) () "places")
  (assert (= (incf x) (+ 4 (- x 3))) () "incf returns new value"))
