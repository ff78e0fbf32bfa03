; expect: violated
(defun kind (x)
  (case x
    (0 'zero)
    ((1 2) 'few)
    (otherwise 'many)))
(let ((a (sym-int 'a 0 4)))
  (assert (not (eq (kind a) 'many)) () "not many"))
