; tester: unsupported
; ~b ~x ~r
(let ((x (sym-int 'x 0 3)))
  (assert (equal (format nil "~b" 5) "101") () "binary")
  (assert (equal (format nil "~x" 255) "FF") () "hex")
  (assert (equal (format nil "~r" x) (cond ((= x 0) "zero") ((= x 1) "one") ((= x 2) "two") (t "three"))) () "radix"))
