; expect: violated
;; In `ecase`, `(t …)` and `(otherwise …)` are clauses for the keys T and OTHERWISE, not
;; defaults (SBCL): any other key is a type-error. `typecase`'s `t` is the type T anywhere.
(let* ((x (sym-int 'x 0 4))
       (s (cond ((= x 3) 'otherwise) ((= x 2) t) (t x))))
  (assert (eq (ecase s (0 :zero) (t :tee) (otherwise :ow)) :zero) () "ecase keys")
  (assert (eq (typecase x (string :s) (t :tee) (integer :int)) :tee) () "typecase t before the end")
  (assert (eq (case x (0 :zero) (otherwise :ow)) (if (= x 0) :zero :ow)) () "case otherwise last"))
