; three booleans, a violation only when all three hold
(let ((a (sym-bool 'a)) (b (sym-bool 'b)) (c (sym-bool 'c)))
  (assert (not (and a b c)) () "not all"))
