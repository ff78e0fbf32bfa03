; tester: unsupported
; hash tables
(let ((h (make-hash-table)) (x (sym-int 'x 0 3)))
  (setf (gethash :k h) x)
  (assert (= (gethash :k h) x) () "gethash"))
