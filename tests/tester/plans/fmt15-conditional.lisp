; tester: unsupported
; ~[ ~] and ~:[ ~]
(let ((b (sym-bool 'b)))
  (assert (equal (format nil "~:[no~;yes~]" b) (if b "yes" "no")) () "cond"))
