; expect: violated
; `ctypecase` of the places SBCL takes as its key (hunt7 002: other key forms are rejected):
; a variable, `car`, `nth`, `second`, `third` of a list; no match is a `type-error` (n = 2).
(let* ((n (sym-int 'n 0 2))
       (l (list n 1.5 "s"))
       (v (if (= n 1) 'sym n)))
  (assert (eq (ctypecase (car l) (integer 'i)) 'i))
  (assert (eq (ctypecase (nth 1 l) (float 'f)) 'f))
  (assert (eq (ctypecase (second l) (real 'r)) 'r))
  (assert (eq (ctypecase (third l) (string 's)) 's))
  (assert (eq (ctypecase v (integer 'i) (symbol 's)) (if (= n 1) 's 'i)))
  (when (= n 2)
    (ctypecase (first l) (string 's))))
