; &rest collects the remaining arguments
(defun count-args (&rest xs) (length xs))
(defun sum-all (&rest xs)
  (let ((s 0)) (dolist (x xs s) (setq s (+ s x)))))
(let ((x (sym-int 'x 0 3)))
  (assert (= (count-args) 0) () "none")
  (assert (= (count-args x x x) 3) () "three")
  (assert (= (sum-all x 1 2) (+ x 3)) () "sum"))
