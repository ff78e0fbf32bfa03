; expect: violated
; (defvar x) leaves x unbound: a dynamic binding binds it, reading it outside is an error.
(defvar *d*)
(defun rd () *d*)
(let ((b (sym-bool 'b)))
  (let ((*d* 5))
    (assert (= (rd) 5) () "bound by let"))
  (when b (rd)))
