; expect: verified
;; `declaim`/`proclaim` of `special` make a variable special everywhere after them: a `let`
;; or a parameter binds it dynamically, so a function that reads it sees the binding.
(declaim (special *q*) (optimize (speed 1)))
(proclaim '(special *p*))
(setq *q* 1)
(setq *p* 10)
(defun rd () (+ *q* *p*))
(defun with-param (*q*) (rd))
(let* ((x (sym-int 'x 0 3)))
  (assert (= (rd) 11) () "global values")
  (let ((*q* x))
    (assert (= (rd) (+ x 10)) () "let binds *q* dynamically"))
  (assert (= (with-param (* 2 x)) (+ (* 2 x) 10)) () "a parameter binds *q* dynamically")
  (let ((*p* x))
    (declare (special *p*))
    (assert (= (rd) (+ 1 x)) () "a redundant local declaration"))
  (assert (= (rd) 11) () "restored"))
