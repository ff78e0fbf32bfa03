; (max) with no arguments: wrong number of arguments
(let ((b (sym-bool 'b)))
  (when b (max)))
