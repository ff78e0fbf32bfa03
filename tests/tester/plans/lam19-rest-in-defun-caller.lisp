; &rest called from inside another function with symbolic arguments
(defun mx (&rest xs) (let ((m (car xs))) (dolist (x xs m) (when (> x m) (setq m x)))))
(defun three (a b c) (mx a b c))
(let ((a (sym-int 'a 0 2)) (b (sym-int 'b 0 2)))
  (assert (= (three a b 1) (max a b 1)) () "max via rest"))
