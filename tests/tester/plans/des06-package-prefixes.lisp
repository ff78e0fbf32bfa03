; package-prefixed designator macros and perform
(defun perform (d) (desig-prop-value d :arm))
(let ((b (sym-bool 'b)))
  (let ((?arm (if b :left :right)))
    (assert (eq (exe:perform (desig:an action (type grasping) (arm ?arm))) ?arm) () "prefixes")
    (assert (eq (desig:desig-prop-value (desig:a motion (arm left)) :arm) :left) () "desig prefix")))
