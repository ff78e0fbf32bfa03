; (cdr 'x) and (first 3): type errors
(let ((n (sym-int 'n 0 2)))
  (cond ((= n 0) (cdr 'x))
        ((= n 1) (first 3))
        (t :fine)))
