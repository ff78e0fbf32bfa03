; reading an undefined variable on one path
(defun f (b) (if b *nowhere* 1))
(let ((b (sym-bool 'b)))
  (f b))
