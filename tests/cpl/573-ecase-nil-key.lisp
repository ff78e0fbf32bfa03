; expect: violated
;; `(nil …)` in `ecase` is the empty key list: the key NIL matches no clause, a type-error.
(let ((b (sym-bool 'b)))
  (ecase b (nil :x) ((t) :y)))
