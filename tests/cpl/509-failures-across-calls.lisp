; A failure signalled deep in a call chain reaches the handler around the call (special
;; bindings and unwind-protect cleanups in between make the clause `unsupported`: CRAM runs it
;; before unwinding, see tests/failures.rs); bindings around the handler stay; a Lisp error in
;; a function is taken by a simple-error clause; a handler in a function sees failures of the
;; functions it calls.
(defvar *depth* 0)
(defvar *cleaned* 0)
(defun deep (n fail)
  (if (= n 0)
      (if fail (cpl:fail "deep failure at ~a" *depth*) *depth*)
      (deep (- n 1) fail)))
(defun guarded (n fail)
  (cpl:with-failure-handling ((cpl:plan-failure (e) (return (list :caught (format nil "~a" e)))))
    (deep n fail)))

(let ((fail (sym-bool 'fail)) (n (sym-int 'n 0 2)))
  (assert (equal (let ((*depth* n)) (unwind-protect (guarded n fail) (incf *cleaned*)))
                 (if fail (list :caught (format nil "deep failure at ~a" n)) n)))
  (assert (= *depth* 0))
  (assert (= *cleaned* 1)))

(defun divide-checked (a b) (if (= b 0) (error "cannot divide ~a by zero" a) (/ a b)))
(let ((b (sym-int 'b 0 2)))
  (assert (equal (cpl:with-failure-handling ((simple-error (e) (return (format nil "~a" e))))
                   (divide-checked 6 b))
                 (if (= b 0) "cannot divide 6 by zero" (/ 6 b)))))
