; ~a and ~d of symbolic integers, including negatives
(let ((x (sym-int 'x -2 2)))
  (assert (equal (format nil "<~a>" x)
                 (cond ((= x -2) "<-2>") ((= x -1) "<-1>") ((= x 0) "<0>") ((= x 1) "<1>") (t "<2>")))
          () "~a int")
  (assert (equal (format nil "~d" x) (format nil "~a" x)) () "~d = ~a"))
