; expect: verified
(let ((a (sym-int 'a 0 2)) (l (list 8 9)))
  (assert (equal `(1 ,a ,@l) (list 1 a 8 9)) () "backquote")
  (assert (equal `(x ,(+ a 1)) (list 'x (+ a 1))) () "nested"))
