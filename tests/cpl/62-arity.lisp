; expect: violated
(defun two (x y) (+ x y))
(let ((a (sym-int 'a 0 1)))
  (when (= a 1) (two a)))
