; tester: unsupported
; error with a condition type and initargs
(let ((b (sym-bool 'b)))
  (when b (error 'simple-error :format-control "bad ~a" :format-arguments (list 1))))
