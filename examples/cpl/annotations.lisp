;;; The annotations. Expect: violated (p and q both true reaches the error).
;; expect: violated
(let ((x (sym-int 'x))                  ; unbounded …
      (y (sym-int 'y 0 9))              ; … or with inclusive bounds (assumed)
      (p (sym-bool 'p))
      (q (sym-bool 'q)))
  (assume (and (>= x 0) (< x y)))       ; prune paths the plan does not care about
  (assert (< x 9) () "x is below 9")     ; CL's assert, with a message
  (assert (<= x y))                      ; or without one
  (when (and p q)
    (error "p and q together are not allowed")))
