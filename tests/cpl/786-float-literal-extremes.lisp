; Float literals far outside every format's range read at once (review7 6: `1e99999` took
; 10-20 s): below half the least subnormal value SBCL reads 0.0; exact values built from
; many digits, trailing zeros and powers of 5 read as SBCL reads them.
(let ((n (sym-int 'n 0 1)))
  (assert (eql 1e-99999 0.0))
  (assert (eql 1d-400 0d0))
  (assert (eql 1d-99999 0d0))
  (assert (eql 7e-46 0.0))
  (assert (eql 2.4d-324 0d0))
  (assert (eql 0.0e99999 0.0))
  (assert (eql 25e-2 0.25))
  (assert (eql 1250000e-7 0.125))
  (assert (eql 3.0517578125d-5 (/ 1d0 32768)))
  (assert (eql 0.50000000000000000000000000000e0 0.5))
  (assert (eql 100000000000000000000000000000000000000e-38 1.0))
  (assert (eql 12345678901234567890123456789e-20 123456789.01234567890123456789))
  (assert (= (+ n 1.5e-5) (+ n 0.000015))))
