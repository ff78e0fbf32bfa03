; tester: reject
; an extra closing paren
(let ((x (sym-int 'x 0 2)))
  (assert (= x x) () "fine")))
