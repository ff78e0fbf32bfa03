; docstring and declarations in a defun, (the fixnum ...)
; tester: unsupported
(defun f (x)
  "Doubles X."
  (declare (type integer x) (optimize speed))
  (the fixnum (* 2 x)))
(let ((x (sym-int 'x -3 3)))
  (assert (evenp (f x)) () "even"))
