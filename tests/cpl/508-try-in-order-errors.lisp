; expect: violated
; try-in-order catches plan failures only: a Lisp error propagates at once (the later forms
; do not run); all forms failing leave an unhandled composite-failure.
(defvar *ran-second* nil)
(let ((k (sym-int 'k 0 2)))
  (case k
    (0 (cpl:try-in-order (error "plain CL error") (setf *ran-second* t)))
    (1 (cpl:try-in-order (cpl:fail "first failed") (cpl:fail "second failed")))
    (t (assert (eq (cpl:try-in-order (cpl:fail "first failed") :second) :second)))))
(assert (not *ran-second*))
