; expect: violated
;; The kind of a number under symbolic values (tests/cpl/592-…): `evenp` of a quotient that may
;; be a ratio is a type error where it is one; a float chosen by a sym is never `eql` to an
;; integer, and printing tells it apart.
(let* ((n (sym-int 'n 0 4)) (q (/ n 2)))
  (assert (evenp q) () "an even quotient"))
(let ((x (if (sym-bool 'b) 1 1.0)))
  (assert (eql x 1) () "the float is not eql to 1")
  (assert (string= (format nil "~a" (* x 3)) "3") () "printing"))
