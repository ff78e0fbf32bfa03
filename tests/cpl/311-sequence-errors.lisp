; expect: violated
; Type errors of the sequence functions: a list argument that is not a list.
(let ((a (sym-int 'a 0 4)))
  (case a
    (1 (find 1 5))
    (2 (assoc 1 (list 1 2)))
    (3 (nthcdr 'x (list 1)))
    (4 (last 7))))
