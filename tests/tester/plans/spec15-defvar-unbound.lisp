; (defvar *x*) without a value leaves *x* unbound in Common Lisp (the prelude makes it nil)
; tester: divergence
(defvar *x*)
(let ((b (sym-bool 'b)))
  (when b (list *x*)))
