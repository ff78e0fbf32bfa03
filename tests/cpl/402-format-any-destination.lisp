; expect: violated
; format checks its control string and arguments whatever the destination.
(defvar *out* t)
(let ((a (sym-int 'a 0 9)))
  (case a
    (0 (format t "~a ~a~%" 1))
    (1 (format nil "~a ~a~%" 1))
    (2 (format *out* "~a ~a" 1))
    (3 (format t "~d" 1 2 3))
    (4 (format t "~"))
    (5 (assert (null (format t "~a ~a~%" 1 2)) () "format t is nil"))
    (6 (assert (equal (format nil "~a-~a" 1 2) "1-2") () "format nil is the string"))
    (7 (assert (null (format *out* "~a" 1)) () "a non-nil stream variable gives nil"))
    (8 (let ((d nil)) (assert (equal (format d "~a" 3) "3") () "a nil destination variable")))
    (9 (format t "~a" (car 5)))))
