; expect: verified
; `(funcall 'f)` calls the global f; `#'f` and `(f)` see the local one; built-ins by #'.
(defun f (x) (+ x 100))
(let ((a (sym-int 'a -2 2)))
  (flet ((f (x) (* x 2)))
    (assert (= (funcall 'f a) (+ a 100)) () "quote is global")
    (assert (= (funcall #'f a) (* a 2)) () "sharp-quote is local")
    (assert (= (f a) (* a 2)) () "call is local"))
  (labels ((f (x) (if (> x 0) (f (- x 1)) x)))
    (assert (= (funcall 'f a) (+ a 100)) () "quote is global in labels")
    (assert (<= (funcall #'f a) 0) () "labels local"))
  (assert (= (funcall #'+ a 1) (+ a 1)) () "funcall of +")
  (assert (= (funcall 'max a 0) (max a 0)) () "funcall of max")
  (assert (= (funcall #'car (list a)) a) () "funcall of car"))
