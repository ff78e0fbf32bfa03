; expect: violated
; A failure in a branch that no handler takes leaves the top level unhandled; so does
; try-all when every branch fails.
(defun perform (x) x)
(let ((k (sym-int 'k 0 2)))
  (cpl:top-level (case k
    (0 (cpl:par (perform :a) (cpl:fail "gripper lost the ~a" 'cup)))
    (1 (cpl:try-all (cpl:fail "one") (cpl:fail "two")))
    (t (cpl:pursue (perform :fine) (cpl:fail "never starts"))))))
