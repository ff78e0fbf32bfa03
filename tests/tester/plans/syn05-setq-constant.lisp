; tester: reject
; assigning a constant
(defconstant +k+ 3)
(let ((b (sym-bool 'b)))
  (when b (setq +k+ 4)))
