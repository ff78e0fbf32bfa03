; expect: violated
(let ((a (sym-int 'a 0 3)) (s 0))
  (loop for x in (list 1 a 3) do (setq s (+ s x)))
  (assert (< s 7) () "list sum"))
