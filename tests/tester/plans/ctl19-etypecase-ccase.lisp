; tester: unsupported
; etypecase
(let ((b (sym-bool 'b)))
  (etypecase (if b 1 "s") (integer :i) (string :s)))
