; tester: reject
; a lambda list with &optional twice
(defun f (a &optional b &optional c) (list a b c))
(f 1)
