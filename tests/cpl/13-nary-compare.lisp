; expect: violated
(let ((a (sym-int 'a 0 3)) (b (sym-int 'b 0 3)) (c (sym-int 'c 0 3)))
  (when (< a b c)
    (assert (>= c 2) () "strictly increasing"))
  (when (<= a b c)
    (assert (/= a b c) () "distinct")))
