; flet with &optional and &key parameters
(defun f (x)
  (flet ((g (a &optional (b 1) &key (c 0)) (+ a b c)))
    (list (g x) (g x 2) (g x 2 :c 3))))
(let ((x (sym-int 'x 0 2)))
  (assert (equal (f x) (list (+ x 1) (+ x 2) (+ x 5))) () "local lambda list"))
