; expect: verified
(let ((a (sym-int 'a 0 3)))
  (assert (= (+ 1/2 1/2) 1) () "ratios add")
  (assert (= (* a 1/3 3) a) () "thirds")
  (assert (< (/ a 4) 1) () "quarter"))
