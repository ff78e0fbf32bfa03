; eql/eq of two freshly consed equal lists is false; equal is true
(let ((x (sym-int 'x 0 2)))
  (assert (not (eql (list x) (list x))) () "fresh lists not eql")
  (assert (not (eq (list 1 2) (list 1 2))) () "fresh lists not eq")
  (assert (equal (list x) (list x)) () "equal"))
