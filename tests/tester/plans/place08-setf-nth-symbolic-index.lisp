; setf of nth with a symbolic index: documented as an `unsupported` violation
; tester: divergence
(let ((l (list 0 0 0)) (i (sym-int 'i 0 2)))
  (setf (nth i l) 5)
  (assert (= (nth i l) 5) () "set"))
