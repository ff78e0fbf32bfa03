; try-all whose every branch fails: CRAM's composite-failure lists the failures in REVERSE
; textual order whatever order they failed in (its child tasks are consed up in reverse);
; try-in-order's lists them in textual order. (Checked against cram2/cram under SBCL.)
(defun perform (x) x)
(defun names (e)
  (let ((fs (cpl:composite-failures e)))
    (list (length fs) (format nil "~a" (first fs)) (format nil "~a" (second fs))
          (format nil "~a" (third fs)))))
(let ((b (sym-bool 'b)))
  (let ((r (cpl:with-failure-handling
               ((cpl:composite-failure (e) (return (names e))))
             (cpl:top-level
               (cpl:try-all (progn (perform :slow) (cpl:fail "one"))
                            (if b (cpl:fail "two") (cpl:fail "deux"))
                            (cpl:fail "three"))))))
    (assert (equal r (list 3 "three" (if b "two" "deux") "one"))))
  (let ((r (cpl:with-failure-handling
               ((cpl:composite-failure (e) (return (names e))))
             (cpl:try-in-order (cpl:fail "one") (if b (cpl:fail "two") (cpl:fail "deux"))))))
    (assert (equal r (list 2 "one" (if b "two" "deux") "NIL")))))
