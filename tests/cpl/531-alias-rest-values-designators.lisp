; expect: violated
;; &rest lists and multiple-value-list are fresh (SBCL conses them per call) but hold the
;; argument lists themselves; a designator property holds the list itself (desig-prop-value
;; returns it); pop returns the element itself.
(defun rest-of (&rest r) r)
(let* ((a (sym-int 'a 0 5))
       (?x (list 1 2))
       (r (rest-of ?x ?x))
       (mv (multiple-value-list (values ?x 3)))
       (d (a location (pose ?x)))
       (st (list ?x))
       (p (pop st)))
  (case a
    (0 (setf (car (first r)) 10))
    (1 (setf (car (car mv)) 10))
    (2 (setf (car (desig-prop-value d :pose)) 10))
    (3 (setf (second p) 10))
    (4 (setf (car r) :gone))
    (5 (setf (car mv) :gone)))
  (assert (equal ?x (case a ((0 1 2) '(10 2)) (3 '(1 10)) (t '(1 2)))) () "x sees it")
  (assert (eq (second r) ?x) () "r holds x")
  (assert (not (equal (desig-prop-value d :pose) '(1 2))) () "pose changed"))
