; expect: violated
;; print, prin1, princ return their object (output is not modelled); terpri returns nil; the
;; argument is evaluated once.
(let ((k (sym-int 'k 0 2))
      (n 0))
  (assert (= (print (incf n)) 1) () "print returns its object")
  (assert (equal (prin1 (list k 'a) t) (list k 'a)) () "prin1")
  (assert (equal (princ "text" nil) "text") () "princ")
  (assert (null (terpri)) () "terpri")
  (assert (= n 1) () "evaluated once")
  (assert (< (print k) 2) () "k below 2"))
