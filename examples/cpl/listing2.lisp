;;; Listing 2 of the paper: a CPL high-level plan with `par` and nested designators.
;;; `perform` is the plan interface; here a mock that records what was asked.
(defparameter *performed* nil)

(defun perform (designator)
  (push designator *performed*)
  t)

(defun place-object (?target-pose ?arm)
  (par
    (perform (a motion (type looking)
                  (target (a location (pose ?target-pose)))))
    (perform (an action (type placing)
                  (arm ?arm) (target (a location (pose ?target-pose)))))))

(let ((pose (sym-int 'pose 0 10)))
  (top-level (place-object pose 'left))  ; a plan: `par` outside one is an error in CRAM
  (assert (= (length *performed*) 2) () "both branches of par were performed")
  ;; The branches of `par` run in either order: find the placing action wherever it is.
  (let ((placing (if (eq (desig-prop-value (first *performed*) :type) :placing)
                     (first *performed*)
                     (second *performed*))))
    (assert (eq (desig-prop-value placing :type) :placing) () "a placing action was performed")
    (assert (= (desig-prop-value (desig-prop-value placing :target) :pose) pose)
            () "the placing target is the requested pose")))
