; A function's body may call a function defined later in the file: the call is resolved
; when it runs, after that defun ran. Recursion through a later definition works too.
(defun caller (x) (+ (callee x) 1))
(defun even-p (n) (if (= n 0) t (odd-p (- n 1))))
(defun callee (x) (* x 2))
(defun odd-p (n) (if (= n 0) nil (even-p (- n 1))))
(let ((a (sym-int 'a 0 4)))
  (assert (= (caller a) (+ (* 2 a) 1)))
  (assert (eq (even-p a) (evenp a))))
