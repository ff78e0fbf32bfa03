; expect: violated
;; `=` and `/=` compare numbers only; `eql`/`equal` compare anything.
(let ((s (if (sym-bool 'b) 'x 1)))
  (assert (equal s s) () "equal is total")
  (assert (eql s s) () "eql is total")
  (when (= s 1)
    (assert (numberp s) () "= of a number")))
