; labels with mutual recursion
(defun parity (n)
  (labels ((ev (k) (if (= k 0) t (od (- k 1))))
           (od (k) (if (= k 0) nil (ev (- k 1)))))
    (ev n)))
(let ((n (sym-int 'n 0 7)))
  (assert (eq (parity n) (evenp n)) () "parity"))
