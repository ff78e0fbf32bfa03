; expect: verified
(let ((a (sym-int 'a 0 2)))
  (let ((x (case a (0 nil) (1 (list a)) (t a))))
    (assert (eq (consp x) (= a 1)) () "consp")
    (assert (eq (listp x) (< a 2)) () "listp")
    (assert (not (consp nil)) () "nil is not a cons")))
