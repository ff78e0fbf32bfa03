; expect: violated
;; sym-real with bounds (the SBCL oracle draws inside them, the bounds and midpoints included).
(let ((r (sym-real 'r 0 1))
      (s (sym-real 's 1/3 3))
      (u (sym-real 'u -1/2 1/2))
      (f (sym-real 'f 0.5 1.5)))
  (assert (<= 0 r 1) () "r in bounds")
  (assert (and (<= 1/3 s) (<= s 3)) () "s in bounds")
  (assert (<= (abs u) 1/2) () "u in bounds")
  (assert (and (>= f 0.5) (<= f 1.5)) () "float bounds")
  (assert (/= s 1/2) () "s may be a half"))
