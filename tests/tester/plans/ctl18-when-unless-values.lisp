; when/unless return the last body value or nil; not/null
(let ((b (sym-bool 'b)))
  (assert (eql (when b 1 2) (if b 2 nil)) () "when")
  (assert (eql (unless b 1 2) (if b nil 2)) () "unless")
  (assert (eq (not b) (null b)) () "not = null"))
