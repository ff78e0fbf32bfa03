; unbounded sym-int
(let ((x (sym-int 'x)))
  (assert (/= (* x x) 25) () "no square root of 25"))
