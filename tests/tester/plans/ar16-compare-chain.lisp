; n-ary comparisons and /= pairwise
(let ((a (sym-int 'a 0 2)) (b (sym-int 'b 0 2)) (c (sym-int 'c 0 2)))
  (assert (eq (< a b c) (and (< a b) (< b c))) () "chain")
  (assert (eq (/= a b c) (and (/= a b) (/= a c) (/= b c))) () "pairwise")
  (assert (eq (= a b c) (and (= a b) (= b c))) () "equal chain"))
