; with-failure-handling / fail (issue 12 made them part of the subset; this plan was "reject"
; before): an `error` clause does not take a plan failure (CRAM: plan-failure is a
; serious-condition), so the failure is unhandled, in SBCL with the prelude as in seecer.
(cpl:with-failure-handling ((error (e) (declare (ignore e)) (return)))
  (cpl:fail "no"))
