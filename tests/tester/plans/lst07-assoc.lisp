; tester: unsupported
; assoc on an alist
(let ((b (sym-bool 'b)))
  (assert (equal (assoc (if b :a :b) '((:a . 1) (:b . 2))) (if b '(:a . 1) '(:b . 2))) () "assoc"))
