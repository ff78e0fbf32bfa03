; labels: the local function sees itself; flet at top level, not in a defun
(let ((n (sym-int 'n 0 5)))
  (labels ((fact (k) (if (<= k 1) 1 (* k (fact (- k 1))))))
    (assert (= (fact n) (cond ((= n 0) 1) ((= n 1) 1) ((= n 2) 2) ((= n 3) 6) ((= n 4) 24) (t 120)))
            () "fact")))
