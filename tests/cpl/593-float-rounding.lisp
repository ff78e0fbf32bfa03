; expect: verified
;; Floats are SBCL's binary values (docs/cpl.md "Numbers"; tests/cpl/593-…): a literal is the
;; nearest binary32 or binary64 value (`0.1` is 13421773/134217728), each operation rounds its
;; result to the nearest value (ties to even), a rational operand is converted first. Under
;; symbolic values too: a float chosen by a sym (each value computed on its own, also where
;; merged states make it an ite) and floats of a symbolic integer where rounding changes
;; nothing. Each assertion states SBCL's answer.
(defun same (a b) (eq (not a) (not b)))
(let* ((i (sym-int 'i 0 3))
       (x (case i (0 0.1) (1 0.2) (2 16777216.0) (t 1.5)))
       (d (case i (0 0.1d0) (1 0.2d0) (2 1d16) (t 1.5d0)))
       (n (sym-int 'n -5 5))
       (b (sym-bool 'b))
       (y (if b 0.1 0.25)))
  (assert (not (= 0.1 0.1d0)) () "0.1 is not 0.1d0")
  (assert (= (rational 0.1) 13421773/134217728) () "rational of 0.1")
  (assert (= (float 16777217) 16777216) () "float rounds to even")
  (assert (= 16777217.0 16777216) () "a literal rounds to even")
  (assert (string= (format nil "~a" (+ 0.1d0 0.2d0)) "0.30000000000000004d0") () "0.1d0 + 0.2d0")
  (assert (not (= (+ 0.1d0 0.2d0) 0.3d0)) () "not 0.3d0")
  (assert (= (+ 0.1 0.2) 0.3) () "but 0.3 in single floats")
  (assert (string= (format nil "~a" (* 1.1d0 1.1d0)) "1.2100000000000002d0") () "1.1d0 squared")
  (assert (string= (format nil "~a" (+ x 1.0)) (case i (0 "1.1") (1 "1.2") (2 "1.6777216e7") (t "2.5"))) () "x + 1.0")
  (assert (eql (+ x 1) (case i (0 1.1) (1 1.2) (2 16777216.0) (t 2.5))) () "x + 1 by eql")
  (assert (string= (format nil "~a" (* d 3))
                   (case i (0 "0.30000000000000004d0") (1 "0.6000000000000001d0") (2 "3.0d16") (t "4.5d0")))
          () "d * 3")
  (assert (string= (format nil "~a" (/ x 3)) (case i (0 "0.033333335") (1 "0.06666667") (2 "5592405.5") (t "0.5")))
          () "x / 3")
  (assert (same (= (+ d 1) d) (= i 2)) () "1d16 + 1 is 1d16")
  (assert (string= (format nil "~a" (float d 1.0)) (case i (0 "0.1") (1 "0.2") (2 "1.0e16") (t "1.5"))) () "double to single")
  (assert (eql (* y 4) (if b 0.4 1.0)) () "y * 4")
  (assert (eql (- y 0.2) (if b -0.1 0.049999997)) () "y - 0.2")
  (assert (= (float n) n) () "float of a small integer is exact")
  (assert (eql (* n 0.5) (/ n 2.0)) () "halving is exact")
  (assert (eql (+ (float n) 1) (float (+ n 1))) () "integer sums are exact")
  (assert (eql (* n 4d0) (float (* 4 n) 1d0)) () "a double product")
  (assert (= (floor (float n)) n) () "floor of a float of n"))
