; tester: unsupported
; char and subseq
(let ((b (sym-bool 'b)))
  (assert (equal (subseq (if b "hello" "world") 1 3) (if b "el" "or")) () "subseq")
  (assert (eql (char "abc" 1) #\b) () "char"))
