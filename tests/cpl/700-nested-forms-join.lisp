; expect: violated
;; A nested form's join: its value, its failure (handled in the spawner or by the outer
;; form's handler), a try-all's composite failure and a throw caught inside the branch, in
;; textual order (the resumed spawner runs when its nested form completes). The last
;; assertion fails when the sym says so.
(defvar *log* nil)
(defun perform (x) (push x *log*) x)
(defun inner (k)
  (cpl:par (progn (perform (list :in k)) k) (perform :other)))
(cpl:top-level
  (assert (equal (cpl:par (list (inner 1) (inner 2)) (perform :c)) '(1 2)))
  (let ((h (cpl:with-failure-handling ((cpl:plan-failure (e) (return :handled)))
             (cpl:par (progn (cpl:par (perform :a) (cpl:fail "inner")) (push :not-here *log*))
                      (perform :b)))))
    (assert (eq h :handled))
    (assert (not (member :not-here *log*))))
  (let ((r (cpl:pursue
             (cpl:with-failure-handling ((cpl:composite-failure (e) (return (length (cpl:composite-failures e)))))
               (cpl:try-all (cpl:fail "one") (cpl:fail "two") (cpl:fail "three")))
             (perform :late))))
    (assert (eql r 3)))
  (let ((v (cpl:try-all (cpl:par (catch 'out (perform :x) (throw 'out :caught)) (perform :y)) (perform :z))))
    (assert (eq v :caught)))
  (let ((s (sym-bool 'bad)))
    (assert (eql (cpl:par (cpl:pursue (if s 8 7) (perform :p)) (perform :q)) 7) () "the first branch of pursue")))
