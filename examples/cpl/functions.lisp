;;; Parameters, local functions, funcall. Expect: verified.
;; expect: verified
(defun area (w &optional (h w) &key (unit 1))
  (* w h unit))

(defun sum-squares (n)
  (labels ((sq (x) (* x x))
           (go-up (i acc) (if (> i n) acc (go-up (+ i 1) (+ acc (sq i))))))
    (go-up 1 0)))

(let ((w (sym-int 'w 1 3)))
  (assert (= (area w) (* w w)) () "square by default")
  (assert (= (area w 2 :unit 10) (* 20 w)) () "with height and unit")
  (assert (= (funcall #'area 2 3) 6) () "funcall")
  (assert (= (sum-squares w) (floor (* w (+ w 1) (+ (* 2 w) 1)) 6)) () "sum of squares")
  (flet ((twice (x) (* 2 x)))
    (assert (= (twice w) (+ w w)) () "flet")))
