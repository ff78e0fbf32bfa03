; a special variable used as a function parameter is bound dynamically
(defvar *arm* :left)
(defun which-arm () *arm*)
(defun with-arm (*arm*) (which-arm))
(let ((b (sym-bool 'b)))
  (assert (eq (with-arm (if b :right :both)) (if b :right :both)) () "param binds special")
  (assert (eq (which-arm) :left) () "restored after call"))
