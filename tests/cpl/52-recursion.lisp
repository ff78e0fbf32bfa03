; expect: violated
(defun fib (n) (if (< n 2) n (+ (fib (- n 1)) (fib (- n 2)))))
(let ((a (sym-int 'a 0 6)))
  (assert (< (fib a) 8) () "fib small"))
