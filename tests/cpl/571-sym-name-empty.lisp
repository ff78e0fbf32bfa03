; expect: violated
;; A sym with an empty name reaches Z3 (a nonlinear constraint): Z3 is given numbered
;; constants, not the plan's names, which need not be Z3 symbols.
(let ((x (sym-int (quote ||) -3 3)))
  (assert (/= (* x x) 4) () "x*x can be 4"))
