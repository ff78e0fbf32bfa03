; return with no enclosing nil block: an error in Lisp (SBCL cannot even run it)
; tester: reject
(let ((x (sym-int 'x 0 3)))
  (when (> x 1) (return 5)))
