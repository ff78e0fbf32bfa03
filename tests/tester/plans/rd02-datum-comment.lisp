; #; is not standard Common Lisp syntax (SBCL: no dispatch function for #;), docs list it as accepted
; tester: divergence
(let ((x (sym-int 'x 0 2)))
  #;(assert nil () "datum comment")
  (assert (>= x 0) () "ok"))
