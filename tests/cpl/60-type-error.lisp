; expect: violated
(let ((a (sym-int 'a 0 2)))
  (when (= a 2)
    (+ a 'oops)))
