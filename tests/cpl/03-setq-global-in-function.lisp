; expect: violated
(defparameter *count* 0)
(defun bump (n) (setq *count* (+ *count* n)) *count*)
(let ((k (sym-int 'k 0 3)))
  (bump k)
  (bump 1)
  (assert (< *count* 4) () "count grew too much"))
