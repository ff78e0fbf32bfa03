; expect: violated
(let ((a (sym-int 'a 1 4)))
  (let ((q (/ a 2)))
    (assert (< q 2) () "half is small")
    (assert (= (* q 2) a) () "exact")))
