; equal on strings is case sensitive; stringp
(let ((b (sym-bool 'b)))
  (let ((s (if b "Kitchen" "kitchen")))
    (assert (stringp s) () "stringp")
    (assert (equal s "kitchen") () "equal case-sensitive")))
