; expect: verified
(let ((a (sym-int 'a -7 7)) (b (sym-int 'b -3 3)))
  (assume (/= b 0))
  (assert (= a (+ (* (floor a b) b) (mod a b))) () "floor and mod agree")
  (assert (or (= (mod a b) 0) (eq (< (mod a b) 0) (< b 0))) () "mod has the divisor's sign")
  (assert (= (floor -7 2) -4) () "floor -7 2")
  (assert (= (mod -7 2) 1) () "mod -7 2")
  (assert (= (mod 7 -2) -1) () "mod 7 -2"))
