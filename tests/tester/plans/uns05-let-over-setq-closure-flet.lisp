; tester: unsupported
; labels assigning an enclosing let variable at top level
(let ((n (sym-int 'n 0 3)) (c 0))
  (labels ((tick (k) (when (> k 0) (setq c (+ c 1)) (tick (- k 1)))))
    (tick n))
  (assert (= c n) () "ticks"))
