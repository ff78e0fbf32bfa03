; tester: unsupported
; concatenate and length of a string
(let ((b (sym-bool 'b)))
  (assert (= (length (concatenate 'string "ab" (if b "c" "de"))) (if b 3 4)) () "concat"))
