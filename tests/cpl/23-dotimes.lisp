; expect: violated
(let ((n (sym-int 'n 0 4)) (s 0))
  (dotimes (i n) (setq s (+ s i)))
  (assert (<= s 3) () "dotimes sum"))
