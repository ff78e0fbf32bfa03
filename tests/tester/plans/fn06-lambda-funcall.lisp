; tester: unsupported
; a lambda expression called with funcall
(let ((x (sym-int 'x 0 3)))
  (assert (= (funcall (lambda (y) (* y y)) x) (* x x)) () "lambda"))
