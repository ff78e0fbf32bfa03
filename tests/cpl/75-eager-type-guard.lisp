; expect: violated
(let* ((k (sym-int 'k 0 2))
       (b (sym-bool 'b))
       (x (if b 'sym 3)))
  (if (and (= k 0) (< x 5)) 1 2))
