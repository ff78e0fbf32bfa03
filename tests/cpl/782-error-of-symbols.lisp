; expect: violated
; `error` of a keyword, `nil` or `t` (computed, so the compiler cannot see it): no condition
; class, SBCL's type-error (hunt7 001). n = 0 holds.
(defun datum (n) (case n (1 :kw) (2 nil) (t t)))
(let ((n (sym-int 'n 0 3)))
  (unless (= n 0)
    (error (datum n)))
  (assert (= n 0)))
