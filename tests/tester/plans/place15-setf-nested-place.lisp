; tester: unsupported
; a nested place (car (cdr l))
(let ((l (list 1 2 3)) (x (sym-int 'x 0 2)))
  (setf (car (cdr l)) x)
  (assert (= (second l) x) () "nested"))
