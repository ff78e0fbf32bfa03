; expect: verified
(let ((a (sym-int 'a 0 2)) (b (sym-int 'b 0 2)))
  (assert (eq (/= a b) (not (= a b))) () "two args")
  (assert (not (/= 1 2 1)) () "pairwise"))
