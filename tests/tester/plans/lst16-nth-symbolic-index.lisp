; nth with a symbolic index: documented as an `unsupported` violation
; tester: divergence
(let ((i (sym-int 'i 0 1)))
  (assert (member (nth i (list 1 2)) (list 1 2)) () "in list"))
