; tester: unsupported
; computed funcall: the function is a variable
(defun inc (x) (+ x 1))
(defun dec (x) (- x 1))
(let ((b (sym-bool 'b)) (x (sym-int 'x 0 2)))
  (let ((fn (if b #'inc #'dec)))
    (assert (= (funcall fn x) (if b (+ x 1) (- x 1))) () "computed funcall")))
