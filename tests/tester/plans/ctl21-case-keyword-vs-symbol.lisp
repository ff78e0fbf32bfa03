; case distinguishes keywords from symbols; cond clause with several body forms
(let ((b (sym-bool 'b)) (n 0))
  (assert (= (case (if b :a 'a) (a 1) (:a 2)) (if b 2 1)) () "kw vs sym")
  (assert (= (cond (b (incf n) (incf n) n) (t -1)) (if b 2 -1)) () "body forms"))
