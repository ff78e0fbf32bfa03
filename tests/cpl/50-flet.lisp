; expect: violated
(defun outer (n)
  (flet ((twice (x) (* 2 x))
         (plus-n (x) (+ x n)))
    (plus-n (twice n))))
(let ((a (sym-int 'a 0 3)))
  (assert (< (outer a) 9) () "three n"))
