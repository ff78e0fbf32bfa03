; an unbounded sym-int whose violation lies outside SBCL's [-6, 6]
(let ((x (sym-int 'x)))
  (assert (/= x 1000) () "x /= 1000"))
