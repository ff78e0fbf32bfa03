; expect: violated
(let ((r (sym-real 'r)))
  (assume (and (>= r -2) (<= r 2)))
  (assert (<= (* r r) 4) () "square bounded")
  (assert (/= (* 2 r) 1) () "not a half"))
