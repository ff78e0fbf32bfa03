; ~a of a symbolic boolean and of a keyword chosen symbolically
(let ((b (sym-bool 'b)))
  (assert (equal (format nil "~a" b) (if b "T" "NIL")) () "~a sym-bool"))
