; expect: violated
; Integers to floats as SBCL's `bignum-to-float` converts them (hunt8 001): past 64 bits
; beyond the significand, the bits it shifts out count in its tie test only in the digits it
; looks at, so a value just above a tie can round down, to even. Checks 0-3 hold in SBCL
; (each float is the one below the nearest); 4-5 are the nearest value (not affected); 6 fails.
(let ((n (sym-int 'n 0 6)))
  (case n
    (0 (assert (= (float (+ (expt 2 88) (expt 2 64) 1)) (float (expt 2 88)))))
    (1 (assert (= (float (+ (expt 2 117) (expt 2 64) 1) 1d0) (float (expt 2 117) 1d0))))
    (2 (assert (= (float (- (+ (expt 2 100) (expt 2 76) 3))) (- (float (expt 2 100))))))
    (3 (assert (= 309485028268089142434332673.0 (float (expt 2 88)))))
    (4 (assert (= (float (+ (expt 2 127) (expt 2 103) 1)) (float (+ (expt 2 127) (expt 2 104))))))
    (5 (assert (= (float (+ (expt 2 60) (expt 2 36) 1)) (float (+ (expt 2 60) (expt 2 37))))))
    (t (assert (= (float (+ (expt 2 88) (expt 2 65) 1)) (float (expt 2 88))) () "two bits up rounds up"))))
