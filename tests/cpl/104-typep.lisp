; expect: verified
;; `typep` with every supported type on every kind of value, checked against SBCL's answers.
(defun value-of (k n)
  (case k
    (0 n) (1 'sym) (2 :kw) (3 nil) (4 t) (5 (list n 2)) (6 "text") (7 (- n)) (8 1/2)
    (t 1000)))
(defun kinds (v)
  (list (typep v 'integer) (typep v 'fixnum) (typep v 'number) (typep v 'real)
        (typep v 'symbol) (typep v 'keyword) (typep v 'list) (typep v 'cons) (typep v 'null)
        (typep v 'boolean) (typep v 'atom) (typep v 't) (typep v 'nil)
        (typep v '(integer 0 3)) (typep v '(integer * 0)) (typep v '(integer 2))
        (typep v '(or symbol cons)) (typep v '(and integer (not (integer 0 0))))))
(let* ((k (sym-int 'k 0 9))
       (n (sym-int 'n -1 4))
       (v (value-of k n))
       (r (kinds v)))
  (assert (equal r
                 (case k
                   ((0 7 9) (let ((i (if (= k 7) (- n) (if (= k 9) 1000 n))))
                              (list t t t t nil nil nil nil nil nil t t nil
                                    (and (>= i 0) (<= i 3)) (<= i 0) (>= i 2) nil (/= i 0))))
                   (1 (list nil nil nil nil t nil nil nil nil nil t t nil nil nil nil t nil))
                   (2 (list nil nil nil nil t t nil nil nil nil t t nil nil nil nil t nil))
                   (3 (list nil nil nil nil t nil t nil t t t t nil nil nil nil t nil))
                   (4 (list nil nil nil nil t nil nil nil nil t t t nil nil nil nil t nil))
                   (5 (list nil nil nil nil nil nil t t nil nil nil t nil nil nil nil t nil))
                   (6 (list nil nil nil nil nil nil nil nil nil nil t t nil nil nil nil nil nil))
                   (8 (list nil nil t t nil nil nil nil nil nil t t nil nil nil nil nil nil))))
          () "typep answers"))
