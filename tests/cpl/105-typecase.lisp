; expect: violated
;; `typecase` picks the first matching clause; `etypecase` and `ctypecase` with no match are
;; type errors; `otherwise`/`t` clauses.
(defun classify (v)
  (typecase v
    (null :empty)
    ((integer 0 2) :small)
    (integer :int)
    (keyword :keyword)
    (symbol :symbol)
    (cons :cons)
    (otherwise :other)))
(defun strict (v)
  (etypecase v
    (integer (+ v 1))
    ((or symbol cons) :thing)))
(defun strict2 (v)
  (ctypecase v
    (integer (* v 2))))
(let* ((k (sym-int 'k 0 6))
       (v (case k (0 nil) (1 1) (2 5) (3 :a) (4 'b) (5 (list 1)) (t "str"))))
  (assert (eq (classify v) (case k (0 :empty) (1 :small) (2 :int) (3 :keyword) (4 :symbol) (5 :cons) (t :other)))
          () "classify")
  (assert (typecase v (t t)) () "t matches")
  (assert (eq (typecase v (keyword :no) (number :num)) (case k (3 :no) ((1 2) :num) (t nil))) () "no match is nil")
  (when (member k '(1 2 3 4 5))
    (assert (eql (strict v) (case k (1 2) (2 6) (t :thing))) () "etypecase"))
  (when (= k 6)
    (strict v))
  (when (= k 3)
    (strict2 v)))
