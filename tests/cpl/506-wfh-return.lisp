; (return x) in a handler makes with-failure-handling return x; (return) in the body
; leaves it too; a failure that does not happen leaves the body's value.
(define-condition lost (cpl:plan-failure) ((what :initarg :what :reader what)))
(let ((k (sym-int 'k 0 2)))
  (assert (equal (list :value
                       (cpl:with-failure-handling
                           ((lost (e) (return (list :recovered (what e)))))
                         (when (= k 0) (cpl:fail 'lost :what 'spoon))
                         (when (= k 1) (return :early))
                         :normal))
                 (list :value (case k (0 '(:recovered spoon)) (1 :early) (t :normal))))))
