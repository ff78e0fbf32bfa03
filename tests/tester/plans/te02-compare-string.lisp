; (< "a" 1): type error
(let ((b (sym-bool 'b)))
  (< (if b "a" 0) 1))
