; The result form of dolist sees the variable bound to nil; that of dotimes sees it bound
; to the number of iterations.
(let ((n (sym-int 'n -1 3)))
  (assert (null (dolist (x (list 1 2 n) x))))
  (assert (equal (dolist (x (list n) (list x n))) (list nil n)))
  (assert (null (dolist (x nil x))))
  (assert (= (dotimes (i n i)) (max n 0)))
  (assert (= (dotimes (i 3 (* i 10))) 30))
  (assert (= (let ((s 0)) (dolist (x (list 1 2 3) (+ s (if x 100 0))) (setq s (+ s x)))) 6)))
