; designator properties: symbols become keywords, numbers and strings literal
(let ((?x (sym-int 'x 0 3)))
  (let ((d (an action (type walking) (to ?x) (speed 2) (label "fast") (mode :quick))))
    (assert (eq (desig-prop-value d :type) :walking) () "type keyword")
    (assert (= (desig-prop-value d :to) ?x) () "?var evaluated")
    (assert (= (desig-prop-value d :speed) 2) () "number")
    (assert (equal (desig-prop-value d :label) "fast") () "string")
    (assert (eq (desig-prop-value d :mode) :quick) () "keyword")
    (assert (null (desig-prop-value d :absent)) () "absent is nil")))
