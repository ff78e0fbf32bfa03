; = on a symbol is a type error
(let ((a (sym-int 'a 0 3)))
  (when (> a 1)
    (assert (= a 'x) () "never reached as assert")))
