; expect: violated
;; Multiple values: `values`, the two values of `floor` and `truncate` (one and two
;; arguments, negative operands), `multiple-value-bind` (missing values are nil, extra ones
;; dropped), `multiple-value-list`, `nth-value`, and the primary value elsewhere.
(let ((a (sym-int 'a -7 7))
      (b (sym-int 'b -3 3)))
  (assume (/= b 0))
  (multiple-value-bind (q r) (floor a b)
    (assert (= a (+ (* q b) r)) () "floor identity")
    (assert (or (= r 0) (eq (minusp r) (minusp b))) () "floor remainder has the divisor's sign"))
  (multiple-value-bind (q r) (truncate a b)
    (assert (= a (+ (* q b) r)) () "truncate identity")
    (assert (or (= r 0) (eq (minusp r) (minusp a))) () "truncate remainder has the dividend's sign"))
  (assert (equal (multiple-value-list (floor a)) (list a 0)) () "floor of one argument")
  (assert (equal (multiple-value-list (truncate 7/2)) (list 3 1/2)) () "truncate of a ratio")
  (assert (= (nth-value 1 (floor a 2)) (mod a 2)) () "nth-value")
  (multiple-value-bind (x y z) (values a b)
    (assert (and (= x a) (= y b) (null z)) () "missing values are nil"))
  (multiple-value-bind (x) (values 1 2 3)
    (assert (= x 1) () "extra values dropped"))
  (assert (= (+ (values a 10) (floor 7 2)) (+ a 3)) () "primary values")
  (assert (null (multiple-value-list (values))) () "no values")
  (assert (equal (multiple-value-list (progn 1 (the integer (values 4 5)))) '(4 5)) () "progn and the")
  (assert (< (nth-value 0 (floor a b)) 5) () "quotient below 5"))
