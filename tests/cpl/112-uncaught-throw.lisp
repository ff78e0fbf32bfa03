; expect: violated
;; A throw no catch waits for, from inside a function, a let and an unwind-protect (whose
;; cleanup still runs), is an error, as SBCL's control-error; a catch for another tag does
;; not stop it.
(defvar *cleaned* nil)
(defun thrower (k)
  (let ((x (* k 2)))
    (unwind-protect (when (= k 1) (throw :missing x))
      (setq *cleaned* t))))
(let ((k (sym-int 'k 0 1)))
  (catch :other (thrower k))
  (assert *cleaned* () "cleanup ran"))
