; tester: unsupported
; a dotted pair from cons
(let ((x (sym-int 'x 0 2)))
  (assert (= (cdr (cons 1 x)) x) () "cdr of pair"))
(let ((l (list 1 2)))
  (assert (equal `((0) . ,l) (cons (list 0) l)) () "dotted backquote"))
