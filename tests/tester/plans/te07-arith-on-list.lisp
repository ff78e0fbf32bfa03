; arithmetic on a list
(let ((l (list 1 2)) (b (sym-bool 'b)))
  (if b (* 2 l) (* 2 (car l))))
