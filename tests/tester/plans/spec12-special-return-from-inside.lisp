; leaving a dynamic binding with return-from restores the special
(defparameter *x* 0)
(defun f (b)
  (let ((*x* 5))
    (when b (return-from f *x*))
    (+ *x* 1)))
(let ((b (sym-bool 'b)))
  (assert (= (f b) (if b 5 6)) () "value")
  (assert (= *x* 0) () "restored after return-from"))
