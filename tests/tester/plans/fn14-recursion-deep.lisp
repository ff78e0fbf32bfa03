; recursion 300 deep, and a symbolic depth
(defun sum-to (n) (if (= n 0) 0 (+ n (sum-to (- n 1)))))
(assert (= (sum-to 300) 45150) () "deep")
(let ((n (sym-int 'n 0 8)))
  (assert (= (sum-to n) (/ (* n (+ n 1)) 2)) () "gauss"))
