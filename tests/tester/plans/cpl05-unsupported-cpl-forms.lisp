; tester: reject
; with-failure-handling / fail (documented as not in the subset yet); SBCL has no CPL runtime
(cpl:with-failure-handling ((error (e) (declare (ignore e)) (return)))
  (cpl:fail "no"))
