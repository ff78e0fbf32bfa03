; expect: violated
;; The write through one variable is seen through the other: an assertion that the other
;; is unchanged fails exactly when a write ran (seecer used to verify this).
(let* ((a (sym-int 'a 0 6))
       (x (list 1 2 3))
       (y x))
  (case a
    (1 (setf (car x) 5))
    (2 (incf (second y)))
    (3 (setf (nth 2 x) 0))
    (4 (decf (first x)))
    (5 (setf (third y) 7)))
  (assert (= (car y) 1) () "car of y is 1")
  (assert (equal x '(1 2 3)) () "x is (1 2 3)"))
