; &key passed nil explicitly is supplied
(defun f (&key (a 5 a-p)) (list a a-p))
(let ((b (sym-bool 'b)))
  (assert (equal (if b (f :a nil) (f)) (if b '(nil t) '(5 nil))) () "nil supplied"))
