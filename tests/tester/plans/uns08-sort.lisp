; tester: unsupported
; sort with #'<
(let ((x (sym-int 'x 0 3)))
  (assert (equal (sort (list 3 x 1) #'<) (if (< x 1) (list x 1 3) (if (< x 3) (list 1 x 3) (list 1 3 x)))) () "sort"))
