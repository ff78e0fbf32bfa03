; return-from a defun from inside a dolist
(defun find-first-above (k l)
  (dolist (e l)
    (when (> e k) (return-from find-first-above e)))
  :none)
(let ((k (sym-int 'k 0 4)))
  (assert (eql (find-first-above k (list 1 3 5)) (cond ((< k 1) 1) ((< k 3) 3) (t 5))) () "first above"))
