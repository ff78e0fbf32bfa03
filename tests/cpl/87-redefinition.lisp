; expect: violated
; Redefinitions: the same text defined twice, local functions inside redefined functions,
; recursion through the current definition, and top-level local functions calling a
; redefined global.
(defun base (x) (flet ((inc (y) (+ y 1))) (inc x)))
(defun user (x) (base x))
(let ((a (sym-int 'a 0 2)))
  (assert (= (user a) (+ a 1)))
  (assert (= (flet ((twice (y) (* 2 (base y)))) (twice a)) (* 2 (+ a 1)))))
(defun base (x) (flet ((inc (y) (+ y 10))) (inc x)))
(let ((a (sym-int 'b 0 2)))
  (assert (= (user a) (+ a 10)))
  (assert (= (flet ((twice (y) (* 2 (base y)))) (twice a)) (* 2 (+ a 10)))))
(defun base (x) (flet ((inc (y) (+ y 1))) (inc x)))
(defun countdown (n) (if (<= n 0) 0 (+ 1 (countdown (- n 1)))))
(assert (= (user 1) 2))
(assert (= (countdown 3) 3))
(defun countdown (n) (if (<= n 0) 100 (countdown (- n 1))))
(let ((c (sym-int 'c 0 3)))
  (assert (= (countdown c) 100))
  (when (= c 3)
    (assert (= (user c) 5))))
