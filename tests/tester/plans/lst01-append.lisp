; append with several arguments, nil arguments and the last argument shared
(let ((x (sym-int 'x 0 2)))
  (assert (equal (append (list x) nil (list 1 2) nil) (list x 1 2)) () "append")
  (assert (null (append)) () "no args")
  (assert (null (append nil nil)) () "nils"))
