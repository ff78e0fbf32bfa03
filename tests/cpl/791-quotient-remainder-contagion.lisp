; expect: violated
; The remainder of floor, truncate, ceiling and round of a double by a single-float divisor
; (hunt8 003): Lisp widens the divisor to a double before `x - q*y`, so `q*y` is not rounded
; to single. Checks 0-6 hold in SBCL; 7 fails.
(let ((k (sym-int 'k 0 7)))
  (case k
    (0 (multiple-value-bind (q r) (floor 16777217d0 1.0) (assert (and (= q 16777217) (= r 0)) () "floor")))
    (1 (multiple-value-bind (q r) (truncate 16777217d0 1.0) (assert (and (= q 16777217) (= r 0)) () "truncate")))
    (2 (multiple-value-bind (q r) (ceiling 16777217d0 1.0) (assert (and (= q 16777217) (= r 0)) () "ceiling")))
    (3 (multiple-value-bind (q r) (round 16777217d0 1.0) (assert (and (= q 16777217) (= r 0)) () "round")))
    (4 (multiple-value-bind (q r) (truncate 6d0 0.3) (assert (and (= q 19) (= r 0.29999977350234985d0)) () "truncate 6d0 0.3")))
    (5 (multiple-value-bind (q r) (floor 33554435d0 2.0) (assert (and (= q 16777217) (= r 1)) () "floor by 2.0")))
    (6 (multiple-value-bind (q r) (floor 7 0.5d0) (assert (and (= q 14) (= r 0) (typep r 'double-float)) () "integer by double")))
    (t (multiple-value-bind (q r) (floor 16777217d0 1.0) (assert (typep r 'single-float) () "the remainder is a double")))))
