; expect: violated
(let ((a (sym-int 'a 0 3)) (log 0))
  (when (> a 1) (incf log 10))
  (unless (> a 2) (incf log 1))
  (assert (eql (when nil 1) nil) () "when nil")
  (assert (/= log 11) () "both ran"))
