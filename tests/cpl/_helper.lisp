; Loaded by 68-load.lisp.
(defvar *helper-loaded* 0)
(setq *helper-loaded* (+ *helper-loaded* 1))
(defun helper-double (x) (* 2 x))
