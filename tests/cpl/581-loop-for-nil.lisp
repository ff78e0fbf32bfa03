; expect: verified
;; `loop` destructures its variables: `for nil` binds none (SBCL accepts it; every other
;; binder rejects nil, t, keywords and defconstants, tests/compile.rs), and `nil` stays the
;; constant in the body.
(defconstant +limit+ 3)
(let ((n (sym-int 'n 0 3)) (hits 0))
  (loop for nil in (list 1 2 3) repeat n do (incf hits))
  (assert (= hits n) () "in")
  (setq hits 0)
  (loop for nil from 1 to n do (assert (null nil) () "nil is nil") (incf hits))
  (assert (= hits n) () "from")
  (assert (<= hits +limit+) () "limit"))
