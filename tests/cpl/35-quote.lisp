; expect: verified
(let ((s (if (> (sym-int 'a 0 1) 0) 'yes 'no)))
  (assert (or (eq s 'yes) (eq s 'no)) () "symbols")
  (assert (equal '(1 (2 x)) (list 1 (list 2 'x))) () "quoted list")
  (assert (null '()) () "empty list"))
