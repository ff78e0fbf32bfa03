; tester: unsupported
; setf of cdr (not in the documented places)
(let ((l (list 1 2 3)) (x (sym-int 'x 0 3)))
  (setf (cdr l) (list x))
  (assert (equal l (list 1 x)) () "cdr"))
