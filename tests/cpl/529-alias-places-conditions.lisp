; expect: violated
;; A place's list can be any form now (the cell is found by identity), a value form that
;; assigns the place's variable changes the old list (SBCL's expansion reads the list
;; first), and a list carried in a condition object is the same object in the handler.
(define-condition carry (cpl:plan-failure) ((data :initarg :data :reader carry-data)))
(let* ((a (sym-int 'a 0 6))
       (x (list 1 2 3))
       (y x)
       (al (list (list 'k 1))))
  (case a
    (0 (setf (car (cdr x)) 20))
    (1 (incf (second (assoc 'k al)) 5))
    (2 (setf (car x) (progn (setq x (list 9 9)) 5)))
    (3 (incf (nth 1 x) (progn (setq x (list 8)) 1)))
    (4 (cpl:with-failure-handling ((carry (e) (setf (car (carry-data e)) :h) (return nil)))
         (cpl:fail 'carry :data x)))
    (5 (setf (car (nthcdr 2 x)) :q)))
  (assert (equal y (case a (0 '(1 20 3)) (2 '(5 2 3)) (3 '(1 3 3)) (4 '(:h 2 3)) (5 '(1 2 :q)) (t '(1 2 3))))
          () "y")
  (assert (equal x (case a (0 '(1 20 3)) (2 '(9 9)) (3 '(8)) (4 '(:h 2 3)) (5 '(1 2 :q)) (t '(1 2 3))))
          () "x")
  (assert (equal al (if (= a 1) '((k 6)) '((k 1)))) () "al")
  (assert (eq x y) () "x is still y"))
