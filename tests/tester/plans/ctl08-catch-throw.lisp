; tester: unsupported
; catch and throw
(defun dig (n) (when (= n 0) (throw 'found :bottom)) (dig (- n 1)))
(let ((n (sym-int 'n 0 3)))
  (assert (eq (catch 'found (dig n)) :bottom) () "thrown"))
