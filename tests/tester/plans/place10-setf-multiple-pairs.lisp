; setf and setq with several pairs, evaluated left to right
(let ((a 0) (b 0) (x (sym-int 'x 0 3)))
  (setf a x b (+ a 1))
  (assert (= b (+ x 1)) () "sequential setf")
  (setq a 1 b a)
  (assert (= b 1) () "sequential setq"))
