; tester: unsupported
; loop for x = ... then ...
(let ((n (sym-int 'n 1 4)) (last 0))
  (loop for x = 1 then (* x 2) repeat n do (setq last x))
  (assert (= last (cond ((= n 1) 1) ((= n 2) 2) ((= n 3) 4) (t 8))) () "then"))
