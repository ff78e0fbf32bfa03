; length of a number: type error
(let ((b (sym-bool 'b)))
  (length (if b 5 (list 1))))
