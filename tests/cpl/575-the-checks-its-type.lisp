; expect: violated
;; `the` checks its value as SBCL does at its default safety: a value not of the type is a
;; type-error (here for x = 2 and x = 3, and for the string); `(values t1 …)` checks the
;; primary value. Every other use returns the value unchanged.
(let* ((x (sym-int 'x 0 3))
       (s (if (sym-bool 'b) "ab" 1)))
  (assert (= (the integer x) x))
  (assert (= (the (or integer string) x) x))
  (assert (equal (multiple-value-list (the (values integer integer) (values x 1))) (list x 1)))
  (assert (equal (the (or string (integer 0 1)) s) s))
  (assert (= (the (integer 0 1) x) x)))
