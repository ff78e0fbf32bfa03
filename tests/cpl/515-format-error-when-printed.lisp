; expect: violated
; A condition's message is formatted when it is printed, not when it is signalled (CL, CRAM):
; `(fail "needs ~a")` or `(error "needs ~a")` without the argument is fine until a handler
; prints it; printing it is the format error.
(let ((k (sym-int 'k 0 3)))
  (assert (eq (cpl:with-failure-handling ((cpl:plan-failure (e) (return :caught)))
                (if (= k 0) (cpl:fail "needs ~a") :ok))
              (if (= k 0) :caught :ok)))
  (assert (eq (cpl:with-failure-handling ((error (e) (return :caught)))
                (if (= k 1) (error "needs ~a") :ok))
              (if (= k 1) :caught :ok)))
  (when (= k 2)
    (cpl:with-failure-handling ((cpl:plan-failure (e) (return (format nil "~a" e))))
      (cpl:fail "needs ~a"))))
