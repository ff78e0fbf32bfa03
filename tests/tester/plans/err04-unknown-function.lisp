; calling an undefined function on one path
(let ((x (sym-int 'x 0 3)))
  (when (> x 2) (frobnicate x))
  (assert (< x 3) () "small"))
