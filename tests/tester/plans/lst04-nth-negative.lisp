; nth with a negative (concrete) index: type error on that path
(let ((b (sym-bool 'b)))
  (nth (if b -1 0) (list :a :b)))
