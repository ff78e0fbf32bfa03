; expect: verified
(let ((a (sym-int 'a -2 2)))
  (assert (= (1+ a) (+ a 1)) () "1+")
  (assert (= (1- a) (- a 1)) () "1-")
  (assert (= (- a) (* -1 a)) () "negate")
  (assert (= (+) 0) () "empty sum")
  (assert (= (*) 1) () "empty product"))
