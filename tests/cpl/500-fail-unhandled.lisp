; expect: violated
; Every form of `fail` (no arguments, a control string, a condition type with a slot) left
; unhandled is an unhandled-failure violation naming the type and the message.
(define-condition object-dropped (cpl:plan-failure)
  ((object :initarg :object :reader dropped-object)))
(define-condition gripper-empty (cpl:plan-failure) ()
  (:report "the gripper is empty"))

(defun attempt (k)
  (case k
    (0 (cpl:fail))
    (1 (cpl:fail "lost the ~a at ~a" 'cup 3))
    (2 (cpl:fail 'object-dropped :object 'cup))
    (3 (cpl:fail 'gripper-empty))
    (t :fine)))

(attempt (sym-int 'k 0 4))
