; expect: verified
;; An element of a list is shared, not copied: nth, car, find, assoc return the sublist
;; itself; a list holding a list twice sees a write once for both; dolist's variable is
;; the element.
(let* ((a (sym-int 'a 0 7))
       (x (list 1 2))
       (h (list x x))
       (al (list (list 'a 1) (list 'b 2)))
       (e (assoc 'b al))
       (f (find x h))
       (k (nth 1 h)))
  (case a
    (0 (setf (car x) 5))
    (1 (setf (car (car h)) 5))
    (2 (setf (car f) 5))
    (3 (setf (first k) 5))
    (4 (setf (second e) 20))
    (5 (incf (second (assoc 'a al)) 10))
    (6 (dolist (s al) (setf (car s) 'z)))
    (7 (setf (nth 1 (nth 0 h)) 5)))
  (assert (equal h (case a ((0 1 2 3) '((5 2) (5 2))) (7 '((1 5) (1 5))) (t '((1 2) (1 2)))))
          () "h")
  (assert (eq (first h) (second h)) () "h holds x twice")
  (assert (equal al (case a (4 '((a 1) (b 20))) (5 '((a 11) (b 2))) (6 '((z 1) (z 2)))
                      (t '((a 1) (b 2)))))
          () "al")
  (assert (eq e (second al)) () "assoc returns the element"))
