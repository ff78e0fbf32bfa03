; double floats are not exact decimals: (+ 0.1d0 0.2d0) /= 0.3d0 in SBCL (docs: seecer's reals are exact)
; tester: divergence
(let ((b (sym-bool 'b)))
  (assert (/= (+ 0.1d0 0.2d0) 0.3d0) () "binary floats"))
