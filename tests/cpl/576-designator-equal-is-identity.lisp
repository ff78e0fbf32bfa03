; expect: verified
;; Designators are objects: `equal`, `eql` and `member` with either test are true for the same
;; designator (a variable's value passed on) and false for two made separately, even with
;; the same properties.
(defun same-kind (d) d)
(let* ((k (if (sym-bool 'b) 'cup 'plate))
       (d1 (an object (type k)))
       (d2 (an object (type k)))
       (ds (list d1 (same-kind d2))))
  (assert (equal d1 d1) () "equal to itself")
  (assert (not (equal d1 d2)) () "two designators with equal properties are not equal")
  (assert (equal (same-kind d1) d1) () "passed on, still the same object")
  (assert (not (equal (list d1) (list d2))) () "nor are lists of them")
  (assert (equal (member d2 ds :test #'equal) (cdr ds)) () "member :test equal finds d2 itself")
  (assert (eq (car (member d1 ds)) d1) () "member finds d1 by eql"))
