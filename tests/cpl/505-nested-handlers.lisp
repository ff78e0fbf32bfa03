; Nested handlers: an inner one that falls through lets the outer one handle (its retry
; re-runs the outer body, inner handler included); clauses of one form are tried in order,
; a second matching clause runs when the first falls through; a failure in a clause goes to
; the handlers outside (the clause's own form is no longer active).
(defvar *log* nil)
(let ((runs 0))
  (assert (equal (cpl:with-retry-counters ((outer 1))
                   (cpl:with-failure-handling
                       ((cpl:plan-failure (e)
                          (push :outer *log*)
                          (cpl:do-retry outer (cpl:retry))))
                     (cpl:with-failure-handling
                         ((cpl:plan-failure (e) (push :inner *log*)))
                       (incf runs)
                       (push (list :body runs) *log*)
                       (if (< runs 2) (cpl:fail "fail in run ~a" runs) (list :ok runs)))))
                 '(:ok 2)))
  (assert (equal (reverse *log*) '((:body 1) :inner :outer (:body 2)))))

(let ((b (sym-bool 'b)) (seen nil))
  (assert (eq (cpl:with-failure-handling
                  ((cpl:simple-plan-failure (e) (push :first seen))
                   (cpl:plan-failure (e) (push :second seen) (return :second)))
                (when b (cpl:fail "x"))
                :no-failure)
              (if b :second :no-failure)))
  (assert (equal seen (if b '(:second :first) nil))))

(let ((b (sym-bool 'b2)))
  (assert (eq (cpl:with-failure-handling ((cpl:plan-failure (e) (return :outer)))
                (cpl:with-failure-handling ((cpl:plan-failure (e) (cpl:fail "from the clause")))
                  (when b (cpl:fail "first"))
                  :none))
              (if b :outer :none))))
