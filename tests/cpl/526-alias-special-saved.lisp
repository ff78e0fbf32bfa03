; expect: verified
;; The saved value of a special binding is the same object: a write through an alias
;; while the binding is in force is there when the binding ends.
(defvar *s* (list 1 2 3))
(defun write-saved (old) (setf (car old) 9))
(defun inner () (setf (second *s*) 8))
(let* ((a (sym-int 'a 0 3))
       (old *s*)
       (new (list 7 7)))
  (let ((*s* new))
    (case a
      (0 (write-saved old))
      (1 (inner))
      (2 (write-saved old) (inner))
      (t (setf (third old) 0))))
  (assert (eq *s* old) () "restored")
  (assert (equal *s* (case a (0 '(9 2 3)) (1 '(1 2 3)) (2 '(9 2 3)) (t '(1 2 0)))) () "*s*")
  (assert (equal new (if (member a '(1 2)) '(7 8) '(7 7))) () "new"))
