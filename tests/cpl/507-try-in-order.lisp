; try-in-order: the first form that does not fail gives the value; all failing signal a
; composite-failure holding the failures in order; a return in a form leaves it.
(defun step-fails (i fails) (if fails (cpl:fail "step ~a failed" i) (list :step i)))

(let ((f0 (sym-bool 'f0)) (f1 (sym-bool 'f1)) (f2 (sym-bool 'f2)))
  (let ((r (cpl:with-failure-handling
               ((cpl:composite-failure (e)
                  (let ((fs (cpl:composite-failures e)))
                    (return (list :all-failed (length fs)
                                  (format nil "~a" (first fs)) (format nil "~a" (third fs)))))))
             (cpl:try-in-order (step-fails 0 f0) (step-fails 1 f1) (step-fails 2 f2)))))
    (assert (equal r (cond ((not f0) '(:step 0))
                           ((not f1) '(:step 1))
                           ((not f2) '(:step 2))
                           (t '(:all-failed 3 "step 0 failed" "step 2 failed"))))))
  (assert (eq (cpl:try-in-order (when f0 (cpl:fail "x")) (return :returned) :third)
              (if f0 :returned nil))))
