; expect: violated
;; Where rounding decides an assertion (tests/cpl/594-…): seecer used to compute floats as
;; exact decimals and said "verified" for each of these; SBCL violates them on these paths.
(let* ((b (sym-bool 'b))
       (x (if b 0.1d0 0.5d0))
       (n (sym-int 'n 0 3)))
  (assert (< n 4) () "n")
  (assert (= (+ x 0.2d0) (if b 0.3d0 0.7d0)) () "0.1d0 + 0.2d0 is 0.3d0")
  (assert (= (rational (if b 0.1 0.5)) (if b 1/10 1/2)) () "0.1 is 1/10")
  (assert (/= (float (if b 16777216 16777217)) 16777216) () "16777217 is a single float")
  (assert (not (= 0.1 0.1d0)) () "0.1 is not 0.1d0")
  (assert (= 0.1 0.1d0) () "0.1 is 0.1d0"))
