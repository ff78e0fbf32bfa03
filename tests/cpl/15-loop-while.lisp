; expect: violated
(let ((n (sym-int 'n 0 4)) (i 0) (s 0))
  (loop while (< i n) do (setq s (+ s i)) (setq i (+ i 1)))
  (assert (< s 6) () "sum below six"))
