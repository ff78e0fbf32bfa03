; A float sum with a product of a bounded integer (hunt7 006: Z3 did not decide whether
; n·n + 2n stays an integer within 2^24, the exactness condition of `+`; the bounds do).
(let ((n (sym-int 'n 0 4000)))
  (assert (numberp (+ (* n 2.0) (* n n))))
  (assert (= (+ (* n 2.0) (* n n)) (* n (+ n 2))))
  (assert (= (- (* n n) (* n 2.0)) (* n (- n 2)))))
