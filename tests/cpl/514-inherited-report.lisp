; expect: violated
; A subtype inherits its nearest ancestor's :report (CL; CRAM prints "base report" for both);
; unhandled, the message is "unhandled failure SUB-F: base report".
(define-condition base-f (cpl:plan-failure) () (:report "base report"))
(define-condition sub-f (base-f) ())
(define-condition sub-sub-f (sub-f) ())
(let* ((k (sym-int 'k 0 2))
       (r (cpl:with-failure-handling ((base-f (e) (return (format nil "~a" e))))
            (case k (0 (cpl:fail 'sub-f)) (1 (cpl:fail 'sub-sub-f)) (t (cpl:fail 'base-f))))))
  (assert (string= r "base report"))
  (when (= k 1) (cpl:fail 'sub-f)))
