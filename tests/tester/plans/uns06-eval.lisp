; tester: unsupported
; eval
(let ((x (sym-int 'x 0 2)))
  (assert (= (eval (list '+ x 1)) (+ x 1)) () "eval"))
