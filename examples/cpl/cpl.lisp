;;; CPL: plans, designators and perform. Expect: verified.
;; expect: verified
(defparameter *log* nil)

;; The plan interface, mocked by the environment model (here: a log).
(defun perform (designator)
  (push (desig-prop-value designator :type) *log*)
  (if (eq (desig-prop-value designator :type) :grasping)
      (eq (desig-prop-value designator :arm) :left)
      t))

(cpl:def-cram-function fetch (?obj ?arm)
  (cpl:seq
    (exe:perform (an action (type navigating) (target (a location (near ?obj)))))
    (cpl:par
      (perform (a motion (type looking) (at ?obj)))
      (perform (an action (type grasping) (arm ?arm) (object ?obj))))))

(cpl:def-top-level-cram-function main ()
  (fetch (sym-int 'cup 1 3) :left))

(let ((ok (main)))  ; a top-level function runs as a plan (a top-level inside it is an error)
  (assert ok () "the left arm grasps")
  (assert (equal *log* '(:grasping :looking :navigating)) () "the actions in order"))
