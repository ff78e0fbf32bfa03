; with-retry-counters and do-retry: the body is re-run while the counter lasts; then the
; handler falls through and an outer handler takes the failure. get-counter, reset-counter.
(defun flaky (fails)
  "Fails the first FAILS times it is called in a run."
  (let ((runs 0) (seen nil))
    (let ((r (cpl:with-failure-handling
                 ((cpl:plan-failure (e) (return (list :gave-up runs seen))))
               (cpl:with-retry-counters ((tries 2))
                 (cpl:with-failure-handling
                     ((cpl:simple-plan-failure (e)
                        (push (cpl:get-counter tries) seen)
                        (cpl:do-retry tries (cpl:retry))))
                   (incf runs)
                   (if (<= runs fails)
                       (cpl:fail "attempt ~a failed" runs)
                       (list :ok runs seen)))))))
      r)))

(let ((n (sym-int 'n 0 4)))
  (let ((r (flaky n)))
    (if (<= n 2)
        (assert (equal r (list :ok (+ n 1) (case n (0 nil) (1 '(2)) (2 '(1 2))))))
        (assert (equal r (list :gave-up 3 '(0 1 2)))))))

;; reset-counter sets the count back; do-retry's value is its body's, else nil.
(let ((k (sym-int 'k 0 3)))
  (cpl:with-retry-counters ((c k) (d 1))
    (assert (= (cpl:get-counter c) k))
    (assert (eq (cpl:do-retry c :went) (if (> k 0) :went nil)))
    (assert (= (cpl:get-counter c) (max 0 (- k 1))))
    (cpl:reset-counter c)
    (assert (= (cpl:get-counter c) k))
    (assert (= (cpl:get-counter d) 1))))
