; expect: violated
;; Issue 7: a string built from a symbolic value is a term, not the sym's name. SBCL
;; violates the first assertion at n = 2, the second at n = -1.
(let ((n (sym-int 'n -2 3)))
  (assert (string/= (format nil "~a" n) "2"))
  (assert (string/= (format nil "~d!" n) "-1!") () "minus one")
  (assert (< (length (format nil "~a" n)) 2) () "two characters")
  (assert (not (string< (format nil "~a" n) "1")) () "before 1")
  (assert (string= (concatenate 'string "x" (format nil "~a" n)) (format nil "x~a" n)) () "concatenate")
  (assert (string= (string-upcase (format nil "~(T~a~)" (> n 0))) (format nil "T~a" (> n 0))) () "upcase")
  (when (= n 1)
    (error "bad ~a and ~s in ~a" n (list n "q" (> n 0)) 'plan)))
