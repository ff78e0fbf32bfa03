; expect: violated
(defun f (a &optional (b 10) c)
  (if c (+ a b 100) (+ a b)))
(let ((x (sym-int 'x 0 5)))
  (assert (= (f x) (+ x 10)) () "default b")
  (assert (= (f x 1) (+ x 1)) () "given b")
  (assert (< (f x 1 t) 104) () "with c"))
