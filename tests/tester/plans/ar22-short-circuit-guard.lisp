; and guards a division: no division-by-zero on the d = 0 path
(let ((d (sym-int 'd -2 2)))
  (when (and (/= d 0) (= (mod 4 d) 0))
    (assert (/= d 0) () "guarded"))
  (assert (or (= d 0) (= (* (/ 4 d) d) 4)) () "fine"))
