; computed sym names
(let ((total 0))
  (dotimes (i 2)
    (incf total (sym-int (format nil "pit-~a" i) 0 2)))
  (assert (/= total 3) () "total not 3"))
