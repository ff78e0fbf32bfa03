; expect: verified
(let ((a (sym-int 'a 0 2)))
  (assert (null (format t "a is ~a~%" a)) () "format t returns nil")
  (assert (equal (format nil "n~a" 5) "n5") () "format nil"))
