; expect: verified
(defun add3 (x) (+ x 3))
(let ((a (sym-int 'a -2 2)))
  (assert (= (funcall #'add3 a) (+ a 3)) () "funcall")
  (assert (= (funcall 'add3 1) 4) () "funcall quoted"))
