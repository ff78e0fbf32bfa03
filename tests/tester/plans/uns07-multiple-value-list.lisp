; tester: unsupported
; multiple-value-list and floor's remainder
(let ((x (sym-int 'x -3 3)))
  (assert (equal (multiple-value-list (floor x 2)) (list (floor x 2) (mod x 2))) () "mvl"))
