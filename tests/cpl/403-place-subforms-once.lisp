; expect: verified
; incf/decf/push/pop/setf evaluate a place's subforms once, left to right, then the
; delta/value (push: the item first), and incf/decf read the place after the delta
; (SBCL's expansion). Every place kind: variable, car, first, second,
; third, nth.
(defvar *c* 0)
(defvar *order* nil)
(defun idx (i) (incf *c*) (push (list 'idx i) *order*) i)
(defun val (v) (push (list 'val v) *order*) v)
(let ((l (list 1 2 3 4))
      (ll (list nil nil nil))
      (x 10)
      (a (sym-int 'a 0 8)))
  (case a
    (0 (incf (nth (idx 0) l) (val 5)))
    (1 (decf (nth (idx 1) l) (val 2)))
    (2 (push (val 9) (nth (idx 2) ll)))
    (3 (push (val 7) (nth (idx 1) ll)) (pop (nth (idx 1) ll)) (setf (nth (idx 3) l) 7))
    (4 (setf (nth (idx 0) l) (val 8) (nth (idx 1) l) (val 6)))
    (5 (incf (car l) (val 3)) (incf (first l) (val 1)) (decf (second l) (val 1))
       (incf (third l) (val 2)) (incf x (val 4)))
    (6 (push (val 0) (second ll)) (push (val 5) (third ll)) (pop (first ll))
       (push (val 2) (car ll)) (setf x (val 1)))
    (7 (incf (nth (idx 1) l) (idx 2)))
    (8 (setf x (val 3)) (incf x (progn (setq x 100) (val 1)))))
  (assert (equal (list *c* (reverse *order*) l ll x)
                 (case a
                   (0 (list 1 '((idx 0) (val 5)) '(6 2 3 4) '(nil nil nil) 10))
                   (1 (list 1 '((idx 1) (val 2)) '(1 0 3 4) '(nil nil nil) 10))
                   (2 (list 1 '((val 9) (idx 2)) '(1 2 3 4) '(nil nil (9)) 10))
                   (3 (list 3 '((val 7) (idx 1) (idx 1) (idx 3)) '(1 2 3 7) '(nil nil nil) 10))
                   (4 (list 2 '((idx 0) (val 8) (idx 1) (val 6)) '(8 6 3 4) '(nil nil nil) 10))
                   (5 (list 0 '((val 3) (val 1) (val 1) (val 2) (val 4)) '(5 1 5 4) '(nil nil nil) 14))
                   (6 (list 0 '((val 0) (val 5) (val 2) (val 1)) '(1 2 3 4) '((2) (0) (5)) 1))
                   (7 (list 2 '((idx 1) (idx 2)) '(1 4 3 4) '(nil nil nil) 10))
                   (t (list 0 '((val 3) (val 1)) '(1 2 3 4) '(nil nil nil) 101))))
          () "each subform once, in order"))
