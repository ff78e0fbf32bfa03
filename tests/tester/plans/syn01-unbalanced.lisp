; tester: reject
; an unclosed list
(let ((x (sym-int 'x 0 2)))
  (assert (= x x) () "fine")
