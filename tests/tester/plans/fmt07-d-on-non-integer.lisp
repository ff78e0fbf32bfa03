; ~d on a ratio, a symbol and a string prints like ~a
(let ((b (sym-bool 'b)))
  (assert (equal (format nil "~d" (if b 1/2 'x)) (if b "1/2" "X")) () "~d non-int")
  (assert (equal (format nil "~d" "s") "s") () "~d string"))
