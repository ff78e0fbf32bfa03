; expect: violated
(let ((a (sym-int 'a -3 2)))
  (assert (>= (floor 10 (+ a 3)) 2) () "quotient"))
