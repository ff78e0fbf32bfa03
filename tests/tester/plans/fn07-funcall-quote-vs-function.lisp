; (funcall 'f) calls the GLOBAL f even when a local f is in scope; (funcall #'f) calls the local one
(defun f () :global)
(defun g ()
  (flet ((f () :local))
    (list (funcall #'f) (funcall 'f))))
(assert (equal (g) '(:local :global)) () "function vs quote")
