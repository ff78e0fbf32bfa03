; error with format arguments of several types
(let ((x (sym-int 'x -1 1)))
  (when (/= x 0)
    (error "bad ~a: ~s ~a" x "str" 'sym)))
