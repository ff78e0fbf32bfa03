; expect: verified
(let ((n (sym-int 'n 0 3)) (l nil))
  (dotimes (i n) (push i l))
  (assert (eq (null l) (zerop n)) () "null")
  (assert (eq (endp l) (= n 0)) () "endp"))
