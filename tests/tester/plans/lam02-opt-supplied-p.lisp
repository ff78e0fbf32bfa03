; &optional with supplied-p, even when the passed value equals the default
(defun f (&optional (b 5 b-p))
  (if b-p (list :given b) (list :default b)))
(let ((x (sym-int 'x 4 6)))
  (assert (equal (f) '(:default 5)) () "not supplied")
  (assert (eq (first (f x)) :given) () "supplied even if = default")
  (assert (equal (f nil) '(:given nil)) () "nil supplied"))
