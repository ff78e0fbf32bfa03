; tester: unsupported
; loop for on
(let ((c 0))
  (loop for tail on (list 1 2 3) do (incf c (length tail)))
  (assert (= c 6) () "on"))
