; expect: verified
(let ((a (sym-int 'a 0 3)) (x 0))
  (assert (= (prog1 x (setq x a)) 0) () "prog1 gives first")
  (assert (= x a) () "after prog1")
  (assert (= (progn (incf x) x) (+ a 1)) () "progn gives last"))
