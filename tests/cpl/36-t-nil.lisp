; expect: verified
(let ((b (sym-bool 'b)))
  (assert (eq (not b) (null b)) () "not is null")
  (assert (if b t (not nil)) () "t and nil"))
