; expect: violated
; A clause of another type does not take the failure: an `error` clause misses a plan
; failure, a plan-failure clause misses a Lisp error, a subtype clause misses its parent.
(define-condition object-dropped (cpl:plan-failure) ())
(define-condition cup-dropped (object-dropped) ())

(let ((k (sym-int 'k 0 3)))
  (case k
    (0 (cpl:with-failure-handling ((error (e) (return :caught)))
         (cpl:fail "not an error")))
    (1 (cpl:with-failure-handling ((cpl:plan-failure (e) (return :caught)))
         (error "not a plan failure")))
    (2 (cpl:with-failure-handling ((cup-dropped (e) (return :caught)))
         (cpl:fail 'object-dropped)))
    (t (assert (eq (cpl:with-failure-handling ((object-dropped (e) (return :caught)))
                     (cpl:fail 'cup-dropped))
                   :caught)))))
