; tester: unsupported
; length of a string literal (length is documented for lists)
(let ((x (sym-int 'x 0 2)))
  (assert (= (length (format nil "~a" x)) 1) () "one digit"))
