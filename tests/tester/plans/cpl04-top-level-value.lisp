; top-level returns the value of its last form
(let ((x (sym-int 'x 0 2)))
  (assert (= (cpl:top-level (+ x 1) (* x 2)) (* x 2)) () "top-level value"))
