; exponential recursion with a concrete argument
(defun fib (n) (if (< n 2) n (+ (fib (- n 1)) (fib (- n 2)))))
(assert (= (fib 15) 610) () "fib 15")
(let ((n (sym-int 'n 0 6)))
  (assert (< (fib n) 8) () "fib n < 8"))
