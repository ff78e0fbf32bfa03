; expect: violated
(load "_helper.lisp")
(let ((a (sym-int 'a 0 5)))
  (assert (< (helper-double a) 9) () "double is small")
  (assert (= *helper-loaded* 1) () "loaded once"))
