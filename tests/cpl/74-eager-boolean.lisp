; expect: violated
(let* ((a (sym-int 'a 0 3))
       (b (sym-bool 'b))
       (x (if b 'sym 3)))
  (when (or (and (= a 1) (> a 0)) (and (= a 2) (< a x)))
    (assert (/= a 2) () "a is not two"))
  (assert (not (and (= a 3) (eq b nil) (<= x 3))) () "not three"))
