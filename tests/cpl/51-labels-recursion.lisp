; expect: verified
(defun fact (n)
  (labels ((go-down (k acc) (if (<= k 1) acc (go-down (- k 1) (* acc k)))))
    (go-down n 1)))
(let ((a (sym-int 'a 0 4)))
  (assert (>= (fact a) 1) () "factorial positive")
  (assert (= (fact 4) 24) () "4!"))
