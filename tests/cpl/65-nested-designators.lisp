; expect: verified
(defun target-x (d) (desig-prop-value (desig-prop-value d :target) :x))
(let ((?x (sym-int 'x 0 5)))
  (let ((d (desig:an action (type placing) (arm left) (target (a location (x ?x) (y 2))))))
    (assert (= (target-x d) ?x) () "nested value")
    (assert (eq (desig-prop-value d :arm) :left) () "symbol becomes keyword")
    (assert (null (desig-prop-value d :speed)) () "missing property")))
