; tester: unsupported
; psetq swaps
(let ((a (sym-int 'a 0 2)) (b 5))
  (psetq a b b a)
  (assert (= a 5) () "swapped"))
