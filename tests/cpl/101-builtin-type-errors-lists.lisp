; expect: violated
;; Each list built-in with a non-list argument: exactly one type error per case.
(defvar *n* 5)
(let ((k (sym-int 'k 0 9)))
  (case k
    (0 (car *n*))
    (1 (cdr *n*))
    (2 (first *n*))
    (3 (rest *n*))
    (4 (second *n*))
    (5 (nth 0 *n*))
    (6 (nth 'a '(1 2)))
    (7 (length *n*))
    (8 (append *n* '(1)))
    (9 (reverse *n*))))
