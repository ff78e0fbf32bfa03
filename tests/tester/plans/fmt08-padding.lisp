; tester: unsupported
; ~3d padding and ~:d grouping
(let ((x (sym-int 'x 0 9)))
  (assert (= (length (format nil "~3d" x)) 3) () "pad")
  (assert (equal (format nil "~:d" 1000000) "1,000,000") () "group"))
