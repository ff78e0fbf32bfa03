; (+ 1 'a): type error on one path only
(let ((x (sym-int 'x 0 3)))
  (if (> x 2) (+ 1 'a) (+ 1 x)))
