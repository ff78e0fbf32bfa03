; expect: violated
; When the retries are used up the handler falls through and the failure leaves the top
; level unhandled (with the message of the last attempt), as wfh-retry-exhausted in CRAM.
(let ((runs 0) (always (sym-bool 'always)))
  (cpl:with-retry-counters ((tries 2))
    (cpl:with-failure-handling
        ((cpl:plan-failure (e)
           (cpl:do-retry tries (cpl:retry))))
      (incf runs)
      (when (or always (= runs 1))
        (cpl:fail "always fails (run ~a)" runs))
      runs)))
