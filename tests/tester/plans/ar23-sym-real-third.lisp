; a symbolic real equal to 1/3: outside SBCL's enumeration domain, found by seecer
(let ((r (sym-real 'r)))
  (assert (/= (* 3 r) 1) () "3r /= 1"))
