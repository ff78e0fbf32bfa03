; expect: violated
(let ((a (sym-int 'a 0 4)))
  (assert (member a (list 0 1 2 3)) () "a is small")
  (assert (equal (member 2 (list 1 2 3)) (list 2 3)) () "member tail"))
