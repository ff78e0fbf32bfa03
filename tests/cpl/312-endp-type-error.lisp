; expect: violated
; endp takes a list (null takes anything): endp of a number or symbol is a type error.
(let ((x (sym-int 'x 0 3)))
  (assert (null (null x)) () "null of a number")
  (assert (endp nil) () "endp nil")
  (assert (not (endp (list x))) () "endp of a cons")
  (case x
    (2 (endp x))
    (3 (endp 'a))))
