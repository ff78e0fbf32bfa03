; a &key default may refer to an earlier key parameter
(defun f (&key (a 1) (b (+ a 10)))
  (list a b))
(let ((x (sym-int 'x 0 4)))
  (assert (equal (f :a x) (list x (+ x 10))) () "b from a")
  (assert (equal (f :b x) (list 1 x)) () "b given"))
