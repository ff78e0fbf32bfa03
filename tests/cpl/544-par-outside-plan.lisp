; expect: violated
; As in CRAM (checked with cram2/cram under SBCL): par, pursue and try-all evaluated while no
; plan runs signal the simple-error "'PAR' form not inside a plan." (a handler of
; `simple-error` takes it); inside a top-level or a def-top-level-cram-function's body they
; run. (CRAM also rejects a top-level inside another, which seecer does not model.)
(defun perform (x) x)
(defun concurrent (k)
  (case k
    (0 (cpl:par (perform :a) (perform :b)))
    (1 (cpl:pursue (perform :a)))
    (t (cpl:try-all (perform :a)))))
(cpl:def-top-level-cram-function main (k) (concurrent k))
(let ((k (sym-int 'k 0 5)))
  ;; Inside plans: fine, any number of them one after the other.
  (assert (eq (main (min k 2)) :a))
  (assert (eq (cpl:top-level (concurrent (min k 2))) :a))
  ;; Outside: the error, which a handler of simple-error takes.
  (assert (equal (cpl:with-failure-handling
                     ((simple-error (e) (return (format nil "~a" e))))
                   (concurrent (min k 2)))
                 (case (min k 2)
                   (0 "'PAR' form not inside a plan.")
                   (1 "'PURSUE' form not inside a plan.")
                   (t "'TRY-ALL' form not inside a plan."))))
  (case k
    (3 (concurrent 0))
    (4 (cpl:top-level (concurrent 1) (concurrent 0)))
    (5 (cpl:par))))
