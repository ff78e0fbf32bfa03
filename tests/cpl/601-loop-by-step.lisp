; expect: violated
;; sbcl: compile
; SBCL's `loop` declares a `by` step positive: a step <= 0 is a type-error (compiled, as
; `sbcl --script` runs files), for `to`, `below` and `downto`, a literal or a computed step.
(let ((k (sym-int 'k -1 2)) (n 0))
  (loop for i from 0 to 3 by k do (incf n) (when (> n 10) (return)))
  (assert (<= n 4) () "up"))
(let ((k (sym-int 'j -1 1)) (n 0))
  (loop for i from 3 downto 0 by (+ k 1) do (incf n) (when (> n 10) (return)))
  (assert (<= n 4) () "down"))
(let ((n 0))
  (loop for i from 0 below 4 by 2 do (incf n))
  (assert (= n 2) () "below by 2"))
