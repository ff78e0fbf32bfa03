; expect: violated
;; `~{~}` with an empty body takes its control string from the arguments (CLHS 22.3.7.4),
;; in each iteration form (`~{`, `~@{`, `~:{`, `~:@{`), with `~^`, empty lists, nested
;; iteration in the taken string and a control string chosen by a sym. Each `error` message
;; must be SBCL's text exactly; the asserts compare strings built from a sym.
(let ((k (sym-int 'k 0 12))
      (n (sym-int 'n 0 3)))
  (case k
    (0 (error "~{~}" "~a " (list 1 2)))
    (1 (error "~@{~}" "~a-" 1 2 3))
    (2 (error "~:{~}" "~a~a," (list (list 1 2) (list 3 4))))
    (3 (error "~:@{~}" "<~a ~a>" (list 1 2) (list 3 4)))
    (4 (error "x~{~}y" "~a" nil))
    (5 (error "~{~}" "~a~^, " (list 1 2 3)))
    (6 (error "~{~}|~a" "~a." (list :p :q) :end))
    (7 (error "~{~}" "~{~a~}" (list (list 1 2) (list 3))))
    (8 (assert (string/= (format nil "~{~}" (if (> n 1) "~a+" "~a-") (list 1 2)) "1+2+")))
    (9 (assert (not (equal (format nil "~{~}" "~a~^, " (list 1 n 3)) "1, 2, 3"))))
    (10 (assert (string/= (format nil "~@{~}" "~a-" n 2) "3-2-")))
    (11 (assert (string/= (format nil "~:{~}" "~a~a," (list (list n 2))) "02,")))
    (t (assert (/= n 2)))))
