; &optional default referring to an earlier parameter
(defun f (a &optional (b (* a 2)))
  (+ a b))
(let ((x (sym-int 'x -3 3)))
  (assert (= (f x) (* 3 x)) () "default uses a")
  (assert (= (f x 1) (+ x 1)) () "given b"))
