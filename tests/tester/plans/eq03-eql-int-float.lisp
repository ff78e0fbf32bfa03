; (eql 1 1.0) and (equal 1 1.0) are false in Lisp; (= 1 1.0) is true (docs: eql differs)
; tester: divergence
(let ((x (sym-int 'x 1 1)))
  (assert (= x 1.0) () "= ok")
  (assert (not (eql x 1.0)) () "eql int float")
  (assert (not (equal x 1.0)) () "equal int float"))
