; (nth 'a l): type error
(let ((b (sym-bool 'b)))
  (when b (nth 'a (list 1 2))))
