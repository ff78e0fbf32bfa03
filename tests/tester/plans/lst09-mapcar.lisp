; tester: unsupported
; mapcar with #'1+
(let ((x (sym-int 'x 0 2)))
  (assert (equal (mapcar #'1+ (list x 1)) (list (+ x 1) 2)) () "mapcar"))
