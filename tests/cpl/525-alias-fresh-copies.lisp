; expect: violated
;; reverse, remove, list, copying append and a backquote copy: a write to the copy is not
;; seen in the original (and the reverse). The assertions state value semantics where it
;; holds and fail where Lisp shares.
(let* ((a (sym-int 'a 0 7))
       (x (list 1 2 3))
       (r (reverse x))
       (rm (remove 9 x))
       (ls (list (car x) (second x)))
       (ap (append x nil))
       (sh (append nil x))
       (bq `(,@x))
       (hd (cons 0 x)))
  (case a
    (0 (setf (car r) 10))
    (1 (setf (car rm) 10))
    (2 (setf (car ls) 10))
    (3 (setf (car ap) 10))
    (4 (setf (car sh) 10))
    (5 (setf (car bq) 10))
    (6 (setf (car hd) 10))
    (7 (setf (second hd) 10)))
  (assert (equal x '(1 2 3)) () "x unchanged"))
