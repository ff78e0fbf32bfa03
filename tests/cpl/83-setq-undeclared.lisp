; expect: violated
; setq of an undeclared variable inside a function assigns the global, as in Lisp: reading
; it is fine after the assignment ran, and undefined before.
(defun f (x) (if (> x 0) (setq y 1) 2))
(let ((a (sym-int 'a -1 1)))
  (f a)
  (assert (= y 1)))
