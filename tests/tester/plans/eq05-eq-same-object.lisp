; eq of a list with itself is true
(let* ((x (sym-int 'x 0 2)) (l (list x 1)) (m l))
  (assert (eq l m) () "same object")
  (assert (eql l l) () "eql self"))
