; cond without a matching clause returns nil; a test-only clause returns the test value
(let ((x (sym-int 'x 0 4)))
  (assert (null (cond ((> x 10) :big))) () "no match")
  (assert (eql (cond ((and (> x 2) x)) (t :small)) (if (> x 2) x :small)) () "test value"))
