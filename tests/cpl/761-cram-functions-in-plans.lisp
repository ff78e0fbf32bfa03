; expect: verified
;; CRAM functions inside a plan: what runs the same in CRAM's threads as in one thread (real
;; CRAM, run-cpl --no-wrap: recursion 120; a throw caught inside the body :IN; a failure
;; handled around the call :HANDLED; a special bound inside top-level's body seen by a defun
;; :BOUND; a block inside the body left by return-from 2).
(defvar *s* :global)
(defun rd () *s*)
(def-cram-function fact (n) (if (<= n 1) 1 (* n (fact (- n 1)))))
(def-cram-function twice (n) (+ (fact n) (fact n)))
(def-cram-function catcher (x) (catch 'k (when (> x 1) (throw 'k :in)) :out))
(def-cram-function blocker (xs) (block nil (dolist (x xs) (when (> x 1) (return x)))))
(def-cram-function failer (x) (when (> x 2) (fail "boom")) :ok)
(def-cram-function keyed (&key (a 1) (b 2)) (list a b))
(def-cram-function reads () *s*)
(def-top-level-cram-function main (x)
  (assert (= (fact (+ x 1)) (if (= x 0) 1 (if (= x 1) 2 (if (= x 2) 6 24)))) () "fact")
  (assert (= (twice 3) 12) () "twice")
  (assert (eq (catcher x) (if (> x 1) :in :out)) () "catch inside")
  (assert (eql (blocker (list x 0 3)) (if (> x 1) x 3)) () "block inside")
  (assert (eq (with-failure-handling ((plan-failure (e) (declare (ignore e)) (return :handled)))
                (failer x))
              (if (> x 2) :handled :ok))
          () "failure reaches the handler around the call")
  (assert (equal (keyed :b x) (list 1 x)) () "keys")
  (assert (eq (let ((*s* :bound)) (rd)) :bound) () "a binding inside the body")
  (assert (eq (reads) :global) () "global value")
  (assert (eq (block b (dolist (y (list 1 2)) (when (= y 2) (return-from b :left)))) :left) () "own block"))
(let ((x (sym-int 'x 0 3)))
  (main x)
  (top-level
    (assert (eq (catch 'k (throw 'k :in)) :in) () "catch inside top-level")
    (assert (eq (let ((*s* :bound)) (rd)) :bound) () "binding inside top-level")))
