; expect: verified
(defparameter *depth* 0)
(defun current () *depth*)
(defun nested (x)
  (let ((*depth* (+ *depth* x)))
    (current)))
(let ((a (sym-int 'a 0 3)))
  (assert (= (nested a) a) () "dynamic binding seen by callee")
  (assert (= *depth* 0) () "restored"))
