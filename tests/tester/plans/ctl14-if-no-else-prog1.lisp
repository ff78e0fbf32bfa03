; if without else gives nil; prog1 returns the first form's value after running the rest
(let ((x (sym-int 'x 0 3)) (y 0))
  (assert (null (if (> x 5) :big)) () "if nil")
  (assert (= (prog1 y (setq y (+ x 1))) 0) () "prog1 first")
  (assert (= y (+ x 1)) () "prog1 ran rest"))
