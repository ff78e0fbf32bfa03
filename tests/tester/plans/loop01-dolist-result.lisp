; dolist with a result form that refers to an accumulator; the var is nil in the result form
(let ((x (sym-int 'x 0 3)) (acc 0))
  (assert (= (dolist (e (list x 1 2) acc) (incf acc e)) (+ x 3)) () "dolist result"))
