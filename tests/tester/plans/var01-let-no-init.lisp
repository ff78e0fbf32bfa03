; let without init forms; let* rebinding the same name
(let ((x (sym-int 'x 0 2)))
  (let (a (b))
    (assert (and (null a) (null b)) () "nil init"))
  (let* ((y x) (y (+ y 1)))
    (assert (= y (+ x 1)) () "let* rebinding")))
