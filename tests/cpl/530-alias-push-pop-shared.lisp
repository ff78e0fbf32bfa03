; expect: violated
;; push/pop of a list place whose list is shared: the other holder sees the new element.
(let* ((a (sym-int 'a 0 4))
       (stacks (list nil (list 1)))
       (view (cdr stacks))
       (copy (list (first stacks) (second stacks))))
  (case a
    (1 (push 5 (second stacks)))
    (2 (pop (car view)))
    (3 (push 6 (first view)) (pop (nth 1 stacks)))
    (4 (push 7 (first stacks))))
  (assert (equal (car view) '(1)) () "view unchanged")
  (assert (equal copy '(nil (1))) () "copy unchanged")
  (assert (equal (car view) (second stacks)) () "view is the tail"))
