; equal on strings, eql on characters
(let ((b (sym-bool 'b)))
  (assert (eql #\a #\a) () "chars")
  (assert (equal (if b "ab" "ab") "ab") () "strings equal"))
