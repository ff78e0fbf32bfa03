; a property value that is a form (not a symbol) is evaluated; t and nil stay t and nil
(let ((x (sym-int 'x 0 2)))
  (let ((d (a location (x (+ x 1)) (y (list x 0)) (free t) (blocked nil))))
    (assert (= (desig-prop-value d :x) (+ x 1)) () "form")
    (assert (equal (desig-prop-value d :y) (list x 0)) () "list form")
    (assert (eq (desig-prop-value d :free) t) () "t")
    (assert (null (desig-prop-value d :blocked)) () "nil")))
