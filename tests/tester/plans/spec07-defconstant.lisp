; defconstant used in arithmetic
(defconstant +max+ 4)
(let ((x (sym-int 'x 0 6)))
  (assume (<= x +max+))
  (assert (<= (* 2 x) (* 2 +max+)) () "bounded"))
