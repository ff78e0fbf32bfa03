; a plan whose correctness depends on the interleaving of par (seecer: one interleaving)
(defparameter *door* :closed)
(defparameter *ok* t)
(defun open-door () (setq *door* :open))
(defun pass () (unless (eq *door* :open) (setq *ok* nil)))
(let ((b (sym-bool 'b)))
  (cpl:top-level
    (cpl:par (open-door) (when b (pass))))
  (assert *ok* () "passed an open door"))
