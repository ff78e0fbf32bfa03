; expect: violated
; Common Lisp's integer constants have SBCL x86-64's values; the fixnum limits bound `fixnum`.
(assert (equal (list most-positive-fixnum most-negative-fixnum array-dimension-limit array-rank-limit
                     array-total-size-limit call-arguments-limit char-code-limit
                     internal-time-units-per-second lambda-parameters-limit multiple-values-limit)
               (list 4611686018427387903 -4611686018427387904 4611686018427387901 129
                     4611686018427387901 4611686018427387903 1114112 1000000
                     4611686018427387903 4611686018427387903))
        () "limits")
(assert (equal (list boole-clr boole-set boole-1 boole-2 boole-c1 boole-c2 boole-and boole-ior
                     boole-xor boole-eqv boole-nand boole-nor boole-andc1 boole-andc2 boole-orc1 boole-orc2)
               (list 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15))
        () "boole")
(defun near-limit (x) (+ most-positive-fixnum x))
(let ((x (sym-int 'x -2 2)))
  (assert (typep (- most-negative-fixnum x) 'fixnum) () "below the negative limit")
  (assert (typep (near-limit (- x)) 'fixnum) () "above the positive limit"))
