; null of a non-list is nil; listp/consp; endp of a number is a type error
(let ((x (sym-int 'x 0 2)))
  (assert (null (null x)) () "null of number")
  (assert (listp nil) () "listp nil")
  (assert (not (consp nil)) () "consp nil")
  (assert (consp (list x)) () "consp")
  (when (= x 2) (endp x)))
