; floor/mod with negative dividends and divisors
(let ((x (sym-int 'x -6 6)) (y (sym-int 'y -3 3)))
  (assume (/= y 0))
  (assert (= x (+ (* (floor x y) y) (mod x y))) () "floor/mod identity")
  (assert (or (= (mod x y) 0) (eq (minusp (mod x y)) (minusp y))) () "mod has sign of divisor"))
