; expect: violated
(defun code (k) (ecase k (1 :one) (2 :two)))
(let ((a (sym-int 'a 1 3)))
  (code a))
