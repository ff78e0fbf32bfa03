; tester: unsupported
; list* and nthcdr
(let ((x (sym-int 'x 0 2)))
  (assert (equal (list* 1 x (list 3)) (list 1 x 3)) () "list*")
  (assert (equal (nthcdr 1 (list x 2)) (list 2)) () "nthcdr"))
