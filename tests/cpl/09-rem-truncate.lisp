; expect: verified
(let ((a (sym-int 'a -7 7)) (b (sym-int 'b -3 3)))
  (assume (not (zerop b)))
  (assert (= a (+ (* (truncate a b) b) (rem a b))) () "truncate and rem agree")
  (assert (< (abs (rem a b)) (abs b)) () "rem is small")
  (assert (= (truncate -7 2) -3) () "truncate -7 2")
  (assert (= (rem -7 2) -1) () "rem -7 2"))
