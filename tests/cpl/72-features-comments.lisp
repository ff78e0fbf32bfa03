; expect: violated
#| a block comment #| nested |# |#
(let ((a (sym-int 'a 0 3))) ; a line comment
  #+sbcl (assert (< a 3) () "sbcl branch")
  #-sbcl (assert nil () "never")
  (assert (>= a 0) () "non-negative"))
