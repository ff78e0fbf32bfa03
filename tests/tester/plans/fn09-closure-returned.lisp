; tester: unsupported
; returning a closure (let over lambda)
(defun make-adder (n) (lambda (x) (+ x n)))
(let ((x (sym-int 'x 0 3)))
  (assert (= (funcall (make-adder 5) x) (+ x 5)) () "closure"))
