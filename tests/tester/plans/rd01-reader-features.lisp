#| block
   comment |#
(let ((x (sym-int 'x 0 2)))
  #+sbcl (assert (>= x 0) () "sbcl feature")
  #-sbcl (assert nil () "never")
  (assert (eql #\Space #\Space) () "char")
  (assert (eq 'CamelCase 'camelcase) () "folded"))
