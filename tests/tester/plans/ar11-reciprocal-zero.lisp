; (/ x) with x = 0 is a division by zero
(let ((x (sym-int 'x 0 2)))
  (/ x))
