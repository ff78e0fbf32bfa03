; backquote with , and ,@
(let ((x (sym-int 'x 0 2)) (l (list 1 2)))
  (assert (equal `(a ,x ,@l b) (list 'a x 1 2 'b)) () "backquote")
  (assert (equal `(,@nil) nil) () "splice nil"))
