; dotimes with a symbolic count, including a negative count (zero iterations)
(let ((n (sym-int 'n -2 4)) (c 0))
  (dotimes (i n) (incf c))
  (assert (= c (max n 0)) () "count"))
