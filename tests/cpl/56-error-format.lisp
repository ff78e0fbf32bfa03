; expect: violated
(defun need-positive (x)
  (if (<= x 0) (error "bad value ~a" 0) x))
(need-positive (sym-int 'a -1 1))
