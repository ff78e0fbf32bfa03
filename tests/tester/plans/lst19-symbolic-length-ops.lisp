; reverse / append / equal on lists of symbolic length
(let ((n (sym-int 'n 0 3)) (m (sym-int 'm 0 3)) (a nil) (b nil))
  (dotimes (i n) (push i a))
  (dotimes (i m) (push i b))
  (assert (= (length (append a b)) (+ n m)) () "append length")
  (assert (eq (equal a b) (= n m)) () "equal iff same length")
  (assert (equal (reverse (reverse a)) a) () "reverse twice"))
