; tester: unsupported
; string= and string-upcase
(let ((b (sym-bool 'b)))
  (assert (string= (string-upcase (if b "ab" "cd")) (if b "AB" "CD")) () "upcase"))
