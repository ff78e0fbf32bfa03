; the value of (return v) inside dolist/dotimes is the loop's value
(let ((k (sym-int 'k 0 4)))
  (assert (eql (dolist (x (list 1 2 3) :none) (when (= x k) (return (* 10 x))))
               (if (<= 1 k 3) (* 10 k) :none)) () "dolist return")
  (assert (eql (dotimes (i 5 :none) (when (= i k) (return i))) k) () "dotimes return"))
