; tester: unsupported
; last, remove, find, position
(let ((x (sym-int 'x 0 2)))
  (assert (equal (last (list 1 x)) (list x)) () "last")
  (assert (equal (remove 1 (list 1 x 1)) (if (= x 1) nil (list x))) () "remove")
  (assert (eql (position x (list 0 1 2)) x) () "position"))
