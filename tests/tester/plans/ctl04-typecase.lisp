; tester: unsupported
; typecase
(defun kind (x) (typecase x (integer :int) (symbol :sym) (t :other)))
(let ((b (sym-bool 'b)))
  (assert (eq (kind (if b 1 'a)) (if b :int :sym)) () "typecase"))
