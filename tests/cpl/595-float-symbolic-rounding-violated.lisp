; expect: violated
;; Rounding of floats computed from a symbolic integer of a small range (tests/cpl/595-…;
;; hunt5 finding 001): seecer enumerates the few values the operands can take on the path and
;; rounds each, so the violations are SBCL's, on SBCL's paths. Before, seecer said
;; "verified" for the first assertion and gave a wrong counterexample for the second.
(let ((n (sym-int 'n 0 2)))
  (assert (= (float (+ 16777216 n)) (+ 16777216 n)) () "single rounding exact"))
(let ((n (sym-int 'm 0 2)))
  (assert (/= (float (+ 16777217 n)) (+ 16777217 n)) () "single rounding"))
(let ((n (sym-int 'k 0 1)))
  (assert (eql (+ 1.0 (* n 1e-8)) 1.0) () "absorbed")
  (assert (eql (* (+ n 0.1d0) 3) (if (= n 0) 0.30000000000000004d0 3.3000000000000003d0)) () "doubles")
  (assert (< (/ (+ n 1) 3.0) 0.5) () "a third"))
