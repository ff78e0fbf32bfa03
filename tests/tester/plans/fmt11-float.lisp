; ~a of a float literal: SBCL prints 1.5 (docs: seecer reads floats as exact rationals)
; tester: divergence
(let ((b (sym-bool 'b)))
  (assert (equal (format nil "~a" (if b 1.5 0.25)) (if b "1.5" "0.25")) () "float"))
