; expect: violated
(let ((a (sym-int 'a 0 2)))
  (assert (eql a a) () "eql")
  (assert (equal (list a 'k) (list a 'k)) () "equal lists")
  (assert (eq :kw :kw) () "keywords")
  (assert (not (eql a 1)) () "a is not one"))
