; tester: unsupported
; getf and setf getf on a plist
(let ((pl (list :a 1 :b 2)) (x (sym-int 'x 0 3)))
  (setf (getf pl :b) x)
  (assert (= (getf pl :b) x) () "getf"))
