; par, pursue and try-all in textual order (seecer --par one, as SBCL runs them): par runs
; every branch and returns the first one's value; a failing branch propagates; pursue
; returns its first branch's value; try-all the first success, a composite-failure if all fail.
(defvar *log* nil)
(defun perform (x) (push x *log*) x)
(cpl:top-level
  (let ((k (sym-int 'k 0 2)))
    (assert (eq (cpl:par (perform :a) (perform :b) (if (= k 0) :c (perform :d))) :a))
    (assert (equal (reverse *log*) (if (= k 0) '(:a :b) '(:a :b :d))))
    (assert (eq (cpl:with-failure-handling ((cpl:plan-failure (e) (return :failed)))
                  (cpl:par (perform :e) (when (= k 1) (cpl:fail "branch ~a" k)) :f))
                (if (= k 1) :failed :e)))
    (assert (eq (cpl:pursue (perform :first) (perform :second)) :first))
    (assert (eq (cpl:try-all (when (< k 2) (cpl:fail "first")) (perform :ok)) (if (< k 2) :ok nil)))
    (assert (eq (cpl:with-failure-handling
                    ((cpl:composite-failure (e) (return (length (cpl:composite-failures e)))))
                  (cpl:try-all (cpl:fail "one") (cpl:fail "two") (if (= k 2) :three (cpl:fail "three"))))
                (if (= k 2) :three 3)))))
