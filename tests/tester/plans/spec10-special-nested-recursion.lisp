; recursive rebinding of a special
(defparameter *level* 0)
(defun descend (n)
  (if (= n 0)
      *level*
      (let ((*level* (+ *level* 1))) (descend (- n 1)))))
(let ((n (sym-int 'n 0 5)))
  (assert (= (descend n) n) () "level = depth")
  (assert (= *level* 0) () "unwound"))
