; tester: unsupported
; unwind-protect cleanup runs on return-from
(defparameter *cleaned* nil)
(defun f (b) (unwind-protect (progn (when b (return-from f 1)) 2) (setq *cleaned* t)))
(let ((b (sym-bool 'b)))
  (f b)
  (assert *cleaned* () "cleanup ran"))
