; which optional arguments are passed depends on a symbolic choice
(defun f (&optional (a 1 a-p) (b 2 b-p))
  (list a a-p b b-p))
(let ((n (sym-int 'n 0 2)))
  (let ((r (cond ((= n 0) (f)) ((= n 1) (f 9)) (t (f 9 8)))))
    (assert (eq (second r) (> n 0)) () "a-p")
    (assert (eq (nth 3 r) (> n 1)) () "b-p")))
