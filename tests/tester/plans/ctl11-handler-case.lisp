; tester: unsupported
; handler-case catching an error
(let ((b (sym-bool 'b)))
  (assert (eq (handler-case (if b (error "boom") :fine) (error () :caught)) (if b :caught :fine)) () "handled"))
