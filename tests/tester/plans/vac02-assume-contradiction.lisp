; two assumes that contradict each other
(let ((x (sym-int 'x 0 5)))
  (assume (< x 2))
  (assume (> x 3))
  (assert (= x 100) () "unreachable"))
