; ~s of numbers (same as ~a), negative ratios inside lists
(let ((x (sym-int 'x 1 3)))
  (assert (equal (format nil "~s" (list (- x) (/ -1 x))) (cond ((= x 1) "(-1 -1)") ((= x 2) "(-2 -1/2)") (t "(-3 -1/3)"))) () "~s nums"))
