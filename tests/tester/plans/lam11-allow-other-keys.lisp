; tester: unsupported
; &allow-other-keys
(defun f (&key (a 1) &allow-other-keys) a)
(let ((x (sym-int 'x 0 2)))
  (assert (= (f :a x :zzz 3) x) () "other keys ignored"))
