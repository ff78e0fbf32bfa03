; expect: verified
(defvar *base* 5)
(defconstant +step+ 2)
(defun next (x) (+ x +step+ *base*))
(let ((x (sym-int 'x -3 3)))
  (assert (> (next x) 3) () "next is big"))
