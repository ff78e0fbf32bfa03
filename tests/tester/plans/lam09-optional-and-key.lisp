; &optional followed by &key
(defun f (a &optional (b 1) &key (c 2))
  (+ a b c))
(let ((x (sym-int 'x 0 3)))
  (assert (= (f x) (+ x 3)) () "defaults")
  (assert (= (f x 10 :c 100) (+ x 110)) () "all given"))
