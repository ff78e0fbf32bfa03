; a sym evaluated again on the same path gets name#2, name#3
(let ((s 0))
  (dotimes (i 3) (incf s (sym-int 'step 0 2)))
  (assert (< s 6) () "not all steps are 2"))
