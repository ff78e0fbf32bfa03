; and/or return values
(let ((x (sym-int 'x 0 3)))
  (assert (eql (and (> x 0) x) (if (> x 0) x nil)) () "and value")
  (assert (eql (or (and (= x 0) :zero) x) (if (= x 0) :zero x)) () "or value")
  (assert (eq (and) t) () "empty and")
  (assert (null (or)) () "empty or"))
