; evenp of a ratio is a type error
(let ((x (sym-int 'x 1 3)))
  (evenp (/ x 2)))
