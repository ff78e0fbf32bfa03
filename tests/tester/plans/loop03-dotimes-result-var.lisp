; in the result form of dotimes the variable equals the count
(let ((n (sym-int 'n 0 4)))
  (assert (= (dotimes (i n i)) n) () "i = n at the end"))
