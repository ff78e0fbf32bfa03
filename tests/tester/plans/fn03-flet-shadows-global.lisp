; flet shadows a global function; inside the flet body of f, f is the GLOBAL f
(defun f (x) (* x 10))
(defun g (x)
  (flet ((f (y) (+ (f y) 1)))
    (f x)))
(let ((x (sym-int 'x 0 3)))
  (assert (= (g x) (+ (* 10 x) 1)) () "flet body calls global f")
  (assert (= (f x) (* 10 x)) () "global intact"))
