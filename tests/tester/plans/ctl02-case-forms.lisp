; case with list keys, otherwise, and nil/t as keys in lists
(defun classify (x)
  (case x
    ((1 2 3) :low)
    ((nil) :none)
    ((t) :true)
    (otherwise :other)))
(let ((n (sym-int 'n 0 4)))
  (assert (eq (classify n) (if (<= 1 n 3) :low :other)) () "numbers")
  (assert (eq (classify nil) :none) () "nil key")
  (assert (eq (classify t) :true) () "t key"))
