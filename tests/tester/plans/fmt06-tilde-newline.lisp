; ~% and ~~ and literal text
(let ((x (sym-int 'x 0 0)))
  (assert (equal (format nil "a~%b~~~a" 7) "a
b~7") () "newline tilde")
  (assert (equal (format nil "~a~%" x) "0
") () "newline after symbolic"))
