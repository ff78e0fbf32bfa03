; nested designators
(let ((?obj (sym-int 'obj 1 3)))
  (let ((d (an action (type fetching) (target (a location (near ?obj))))))
    (assert (= (desig-prop-value (desig-prop-value d :target) :near) ?obj) () "nested")))
