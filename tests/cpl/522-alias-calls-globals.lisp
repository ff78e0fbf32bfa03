; expect: violated
;; Through function arguments (the caller's list is changed), globals and special
;; variables, and a function's result that is its argument.
(defvar *g* (list 1 2 3))
(defun zap (l) (setf (car l) 0))
(defun bump (l i) (incf (nth i l)) l)
(defun zap-global () (setf (second *g*) 20))
(defun pusher (l) (push :p (car l)))
(let* ((a (sym-int 'a 0 5))
       (x (list 1 2 3))
       (ll (list nil (list 7)))
       (h *g*))
  (case a
    (0 (zap x))
    (1 (assert (eq (bump x 2) x) () "bump returns its argument"))
    (2 (zap-global))
    (3 (zap *g*))
    (4 (pusher ll))
    (5 (let ((*g* x)) (zap-global))))
  (assert (equal x (case a (0 '(0 2 3)) (1 '(1 2 4)) (5 '(1 20 3)) (t '(1 2 3)))) () "x")
  (assert (equal h (case a (2 '(1 20 3)) (3 '(0 2 3)) (t '(1 2 3)))) () "h")
  (assert (eq h *g*) () "the global is the same object again")
  (assert (equal ll (if (= a 4) '((:p) (7)) '(nil (7)))) () "ll")
  (assert (not (and (= a 3) (= (car h) 0))) () "zapped the global"))
