; expect: violated
; Defaults see the parameters before them; supplied-p variables; keys named explicitly
; with ((:keyword var) default supplied-p); a call with too few or too many arguments is
; an error when it runs.
(defun od (a &optional (b (* a 2)) (c (+ a b) c-p)) (list a b c c-p))
(defun kd (a &key (b (+ a 1) b-p) ((:size s) (* b 10) s-p)) (list a b b-p s s-p))
(defun two-three (a b &optional c) (list a b c))
(let ((x (sym-int 'x 0 3)))
  (assert (equal (od x) (list x (* 2 x) (* 3 x) nil)))
  (assert (equal (od x 1) (list x 1 (+ x 1) nil)))
  (assert (equal (od x 1 7) (list x 1 7 t)))
  (assert (equal (kd x) (list x (+ x 1) nil (* 10 (+ x 1)) nil)))
  (assert (equal (kd x :size 3) (list x (+ x 1) nil 3 t)))
  (assert (equal (kd x :size 3 :b 0) (list x 0 t 3 t)))
  (assert (equal (two-three 1 2) '(1 2 nil)))
  (when (= x 1) (two-three 1))
  (when (= x 2) (two-three 1 2 3 4)))
