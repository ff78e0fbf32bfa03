;;; Conditionals and non-local exits. Expect: verified.
;; expect: verified
(defun sign-name (n)
  (cond ((< n 0) 'negative)
        ((= n 0) 'zero)
        (t 'positive)))

(defun first-above (limit items)
  (dolist (x items)
    (when (> x limit) (return-from first-above x)))
  nil)

(let ((n (sym-int 'n -2 2)))
  (assert (eq (sign-name n) (case (if (< n 0) -1 (if (= n 0) 0 1)) (-1 'negative) (0 'zero) (otherwise 'positive))))
  (assert (eql (first-above n (list -1 0 1 2 3)) (if (< n 3) (max (+ n 1) -1) nil)))
  (unless (zerop n)
    (assert (or (plusp n) (minusp n)))))
