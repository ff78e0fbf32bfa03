; ~a vs ~s on strings
(let ((b (sym-bool 'b)))
  (let ((s (if b "hi" "yo")))
    (assert (equal (format nil "~a" s) s) () "~a string")
    (assert (equal (format nil "~s" s) (if b "\"hi\"" "\"yo\"")) () "~s string")))
