; expect: violated
(let ((a (sym-int 'a -3 3)) (b (sym-int 'b -3 3)))
  (assert (<= (min a b) (max a b)) () "min below max")
  (assert (>= (abs a) a) () "abs")
  (assert (< (max a b 0) 3) () "max small"))
