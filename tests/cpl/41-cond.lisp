; expect: violated
(defun classify (x)
  (cond ((< x 0) 'neg)
        ((= x 0) 'zero)
        ((> x 2) 'big)
        (t 'small)))
(let ((a (sym-int 'a -1 3)))
  (assert (not (eq (classify a) 'big)) () "not big")
  (assert (eq (cond ((= a 1) 5)) (if (= a 1) 5 nil)) () "cond without t"))
