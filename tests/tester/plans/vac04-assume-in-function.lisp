; assume inside a called function
(defun pick () (let ((v (sym-int 'v 0 9))) (assume (evenp v)) v))
(let ((v (pick)))
  (assert (evenp v) () "even")
  (assert (< v 8) () "less than 8"))
