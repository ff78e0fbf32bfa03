; list built by push with a symbolic length, then nth of a concrete index
(let ((n (sym-int 'n 0 4)) (l nil))
  (dotimes (i n) (push i l))
  (assert (= (length l) n) () "length")
  (assert (eql (nth 0 l) (if (> n 0) (- n 1) nil)) () "head"))
