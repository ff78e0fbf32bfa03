; assert without a message: "assertion FORM failed"
(let ((x (sym-int 'x 0 3)))
  (assert (< x 3)))
