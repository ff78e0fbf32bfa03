; format with too few arguments: SBCL signals a format error
; tester: reject
(let ((x (sym-int 'x 0 2)))
  (format nil "~a ~a" x))
