; every path pruned: the assert is vacuously true
(let ((x (sym-int 'x 0 3)))
  (assume (> x 5))
  (assert nil () "unreachable"))
