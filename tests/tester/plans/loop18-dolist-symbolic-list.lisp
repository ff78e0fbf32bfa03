; dolist over a list built with symbolic length, finding a maximum
(let ((n (sym-int 'n 0 4)) (l nil) (best -1))
  (dotimes (i n) (push (* i i) l))
  (dolist (e l) (when (> e best) (setq best e)))
  (assert (= best (if (= n 0) -1 (* (- n 1) (- n 1)))) () "max"))
