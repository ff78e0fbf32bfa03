; division by zero in /, mod, floor, rem depending on a symbolic divisor
(let ((d (sym-int 'd 0 2)) (op (sym-int 'op 0 3)))
  (case op
    (0 (/ 10 d))
    (1 (mod 10 d))
    (2 (floor 10 d))
    (t (rem 10 d))))
