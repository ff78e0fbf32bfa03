; reverse does not change its argument
(let* ((x (sym-int 'x 0 2)) (l (list x 1 2)) (r (reverse l)))
  (assert (equal r (list 2 1 x)) () "reversed")
  (assert (equal l (list x 1 2)) () "original intact")
  (assert (null (reverse nil)) () "empty"))
