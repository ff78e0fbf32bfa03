; expect: verified
(let ((a (sym-int 'a -2 2)) (b 10))
  (let ((a b) (b a))
    (assert (= a 10) () "let binds in parallel")
    (assert (<= b 2) () "b is old a")))
