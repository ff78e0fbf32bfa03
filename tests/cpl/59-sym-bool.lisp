; expect: violated
(let ((p (sym-bool 'p)) (q (sym-bool 'q)))
  (assert (or p (not p)) () "excluded middle")
  (assert (not (and p q)) () "not both"))
