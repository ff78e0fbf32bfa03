; expect: verified
(let ((a (sym-int 'a 0 2)))
  (assert (eql (and (> a 0) a) (if (> a 0) a nil)) () "and returns last")
  (assert (eql (or (and (= a 0) :zero) a) (if (= a 0) :zero a)) () "or returns first true")
  (assert (and) () "empty and")
  (assert (not (or)) () "empty or"))
