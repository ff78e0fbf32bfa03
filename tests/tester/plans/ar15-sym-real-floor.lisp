; floor of a symbolic real
(let ((r (sym-real 'r)))
  (assume (and (> r -3) (< r 3)))
  (assert (<= (floor r) r) () "floor below")
  (assert (< r (+ (floor r) 1)) () "floor within 1")
  (assert (/= (floor r) -1) () "floor not -1"))
