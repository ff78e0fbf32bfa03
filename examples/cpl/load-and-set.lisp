;;; load and --set. Expect: verified with the defaults; `--set limit=2` makes it violated.
;; expect: verified
(load "lib/limits.lisp")
(let ((n (sym-int 'n 0 3)))
  (assert (within-limit n) () "n is within the limit"))
