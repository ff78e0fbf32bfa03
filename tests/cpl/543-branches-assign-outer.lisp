; expect: violated
; Branches of par, pursue and try-all assign the lexical variables around them (read in
; textual order, as SBCL runs them and seecer --par one); a failing branch's earlier writes
; stay; a function called in a branch sees the writes of the branches before it.
(defvar *log* nil)
(defun perform (x) (push x *log*) x)
(cpl:def-top-level-cram-function main (k)
  (let ((found nil) (n 0) (order nil))
    (cpl:par
      (progn (perform :look) (setf found t) (incf n) (push :a order))
      (progn (perform :reach) (incf n 10) (push :b order)))
    (assert found)
    (assert (= n 11))
    (assert (equal order '(:b :a)))
    (let ((winner nil))
      (cpl:pursue (setf winner :first) (setf winner :second))
      (assert (eq winner :first)))
    (let ((tries 0) (last nil))
      (cpl:with-failure-handling ((cpl:composite-failure (e) (return nil)))
        (cpl:try-all
          (progn (incf tries) (setf last 1) (when (> k 0) (cpl:fail "one")))
          (progn (incf tries) (setf last 2) (cpl:fail "two"))))
      (assert (= tries (if (> k 0) 2 1)))
      (assert (= last (if (> k 0) 2 1))))
    (let ((x k))
      (flet ((double () (setf x (* 2 x))))
        (cpl:par (double) (double) (when (> x 4) (perform :big))))
      (assert (= x (* 4 k)))
      (assert (< x 8) () "x grew to 8 or more"))
    n))
(main (sym-int 'k 0 2))
