; expect: violated
(let ((x (sym-int 'x 0 3)))
  (let ((x (* x 2)))
    (assert (< x 6) () "inner x")
    (let* ((x (+ x 1)) (y x))
      (assert (= y x) () "let* sees the new x")))
  (assert (<= x 3) () "outer x restored"))
