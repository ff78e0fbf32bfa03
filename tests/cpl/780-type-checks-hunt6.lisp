; expect: violated
; Type checks SBCL makes that seecer missed (hunt6 005, 010, 011): `the` of a `values` type checks
; every value that has a type; `dotimes` needs an integer count; `nthcdr` checks its list even
; for index 0; `loop for … on` a non-list; `<`/`>`/`<=`/`>=` of one non-number; `error` of a
; number (hunt6 013: a type-error). Each `k` picks one; k = 8…11 hold.
(let ((k (sym-int 'k 0 12))
      (n (sym-int 'n 1 3)))
  (case k
    (0 (multiple-value-bind (q r) (the (values integer string) (floor 7 n)) (list q r)))
    (1 (the (values integer integer) (floor 7 n)))
    (2 (let ((c 0)) (dotimes (i (/ n 2)) (incf c)) c))
    (3 (let ((c 0)) (dotimes (i 2.5) (incf c)) c))
    (4 (nthcdr 0 (+ n 5)))
    (5 (loop for x on (+ n 4) collect x))
    (6 (< "a"))
    (7 (>= :k))
    (8 (multiple-value-bind (q r) (the (values integer integer) (truncate 7 n))
         (assert (= 7 (+ (* q n) r)))))
    (9 (let ((c 0)) (dotimes (i (* 2 n)) (incf c)) (assert (= c (* 2 n)))))
    (10 (assert (and (< n) (equal (nthcdr 0 (list n)) (list n))
                     (equal (loop for x on (list 1 n) collect (length x)) '(2 1)))))
    (11 (assert (= 1 (the (values integer &optional string) (values 1 2)))))
    (t (error (+ n 4)))))
