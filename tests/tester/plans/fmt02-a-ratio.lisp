; ~a of symbolic ratios
(let ((x (sym-int 'x -2 2)))
  (assert (equal (format nil "~a" (/ x 2))
                 (cond ((= x -2) "-1") ((= x -1) "-1/2") ((= x 0) "0") ((= x 1) "1/2") (t "1")))
          () "~a ratio"))
