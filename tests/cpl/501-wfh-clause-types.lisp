; Clauses match by condition type as in CRAM: plan-failure is a serious-condition, not an
; error, so an `error` clause takes Lisp errors only; (or a b) clauses, subtypes, slot readers,
; `condition` and `t` clauses, and the condition's printed message.
(define-condition object-dropped (cpl:plan-failure)
  ((object :initarg :object :reader dropped-object)
   (tries :initarg :tries :initform 1 :reader dropped-tries)))
(define-condition cup-dropped (object-dropped) ()
  (:report "the cup fell"))

(defun signal-kind (k)
  (case k
    (0 (cpl:fail))
    (1 (cpl:fail "lost ~a" k))
    (2 (cpl:fail 'object-dropped :object 'plate :tries 4))
    (3 (cpl:fail 'cup-dropped :object 'mug))
    (4 (error "lisp error ~a" k))
    (t :no-failure)))

(let ((k (sym-int 'k 0 5)))
  (assert (equal (cpl:with-failure-handling
                     ((cpl:plan-failure (e) (return :pf))
                      (error (e) (return :err)))
                   (signal-kind k))
                 (case k ((0 1 2 3) :pf) (4 :err) (t :no-failure))))
  (assert (equal (cpl:with-failure-handling
                     ((cpl:simple-plan-failure (e) (return :simple))
                      (object-dropped (e) (return (list :dropped (dropped-object e) (dropped-tries e))))
                      (simple-error (e) (return :simple-error)))
                   (signal-kind k))
                 (case k ((0 1) :simple) (2 '(:dropped plate 4)) (3 '(:dropped mug 1))
                   (4 :simple-error) (t :no-failure))))
  (assert (equal (cpl:with-failure-handling
                     (((or cup-dropped simple-error) (e) (return :either))
                      (serious-condition (e) (return :serious)))
                   (signal-kind k))
                 (case k ((3 4) :either) ((0 1 2) :serious) (t :no-failure))))
  (assert (equal (cpl:with-failure-handling ((condition (e) (return :condition)))
                   (signal-kind k))
                 (if (< k 5) :condition :no-failure)))
  (assert (equal (cpl:with-failure-handling ((t (e) (return :t)))
                   (signal-kind k))
                 (if (< k 5) :t :no-failure)))
  ;; A condition prints as its report (a type without one, 2, names the plan's package).
  (assert (equal (cpl:with-failure-handling ((condition (e) (return (if (= k 2) :no-report (format nil "~a" e)))))
                   (signal-kind k))
                 (case k (0 "Plan failure.") (1 "lost 1") (2 :no-report)
                   (3 "the cup fell") (4 "lisp error 4") (t :no-failure)))))
