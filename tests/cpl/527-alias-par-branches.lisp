; expect: verified
;; par branches see the enclosing function's lists: a write in one branch is seen by the
;; later branches and after the par (SBCL runs them in textual order).
(defvar *log* nil)
(defun perform (x) (push x *log*) x)
(defun run (k)
  (let ((x (list 1 2 3)))
    (cpl:par
      (progn (perform :a) (when (> k 0) (setf (car x) 10)))
      (progn (perform (car x)) (when (> k 1) (incf (second x) 5)))
      (perform (list :seen (car x) (second x))))
    x))
(let* ((k (sym-int 'k 0 2))
       (r (cpl:top-level (run k))))
  (assert (equal r (case k (0 '(1 2 3)) (1 '(10 2 3)) (t '(10 7 3)))) () "after par")
  (assert (equal (reverse *log*)
                 (case k (0 '(:a 1 (:seen 1 2))) (1 '(:a 10 (:seen 10 2))) (t '(:a 10 (:seen 10 7)))))
          () "seen in the branches"))
