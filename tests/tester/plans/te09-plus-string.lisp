; (+ 1 "a"): type error
(let ((b (sym-bool 'b)))
  (when b (+ 1 "a")))
