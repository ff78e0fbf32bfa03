; tester: unsupported
; ~{ ~} iteration and ~^
(let ((x (sym-int 'x 0 2)))
  (assert (equal (format nil "~{~a~^,~}" (list x 2 3)) (format nil "~a,2,3" x)) () "iterate"))
