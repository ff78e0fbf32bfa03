; expect: violated
; &aux variables are bound like let* after the other parameters.
(defun ax (a &optional (b 1) &aux (c (+ a b)) d (e (* c 2))) (list a b c d e))
(defun ax-only (&aux (z 5)) z)
(let ((a (sym-int 'a 0 2)))
  (assert (equal (ax a) (list a 1 (+ a 1) nil (* 2 (+ a 1)))))
  (assert (equal (ax a 3) (list a 3 (+ a 3) nil (* 2 (+ a 3)))))
  (assert (= (ax-only) 5))
  (assert (= (flet ((g (x &aux (y (* x x))) y)) (g a)) (* a a)))
  (assert (/= (third (ax a)) 3)))
