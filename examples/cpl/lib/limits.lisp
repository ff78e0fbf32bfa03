;;; Loaded by ../load-and-set.lisp (relative to the loading file).
(defparameter *limit* 5)
(defun within-limit (n) (< n *limit*))
