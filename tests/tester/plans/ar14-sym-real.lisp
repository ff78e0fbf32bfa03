; a symbolic real: its square is positive except at 0
(let ((r (sym-real 'r)))
  (assert (> (* r r) 0) () "square positive"))
