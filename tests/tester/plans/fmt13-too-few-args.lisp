; format with too few arguments: SBCL signals a format error
; tester: divergence (SBCL signals a format-error, which the prelude calls lisp-error; seecer reports an `error` violation with its own message, see docs/cpl.md)
(let ((x (sym-int 'x 0 2)))
  (format nil "~a ~a" x))
