; expect: violated
; &rest collects every argument after the required and optional ones, also through
; funcall and in local functions.
(defun cnt (&rest xs) (length xs))
(defun tail-of (a &rest more) (list a more))
(defun opt-rest (a &optional (b 10) &rest more) (list a b more))
(let ((a (sym-int 'a 0 2)))
  (assert (= (cnt) 0))
  (assert (= (cnt a a a) 3))
  (assert (equal (tail-of a) (list a nil)))
  (assert (equal (tail-of a 1 2) (list a '(1 2))))
  (assert (equal (opt-rest a) (list a 10 nil)))
  (assert (equal (opt-rest a 2) (list a 2 nil)))
  (assert (equal (opt-rest a 2 3 4) (list a 2 '(3 4))))
  (assert (= (funcall #'cnt 1 2 a) 3))
  (assert (equal (funcall 'tail-of a a) (list a (list a))))
  (assert (= (flet ((g (&rest z) (length z))) (g 1 2 3 4)) 4))
  (assert (equal (labels ((h (n &rest acc) (if (= n 0) acc (h (- n 1) n (length acc)))))
                   (h 2 9 9 9))
                 '(1 2)))
  (assert (equal (flet ((k (x &optional y &rest r) (list x y r))) (k a)) (list a nil nil)))
  ;; A wrong expectation, on one value only.
  (when (= a 2)
    (assert (= (cnt a a) 3))))
