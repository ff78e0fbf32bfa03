; expect: violated
(let ((x (sym-int 'x 0 3)))
  (assert (< x 3))
  (assert (> (* x x) -1)))
