; tester: unsupported
; apply with a spread list
(defun add3 (a b c) (+ a b c))
(let ((x (sym-int 'x 0 3)))
  (assert (= (apply #'add3 x (list 1 2)) (+ x 3)) () "apply"))
