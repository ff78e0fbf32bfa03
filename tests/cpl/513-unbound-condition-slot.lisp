; expect: violated
; Reading a condition slot that got no value (no initarg given, no :initform) is an error
; (CRAM under SBCL: SIMPLE-ERROR "Unbound condition slot: O"); a given or initform slot reads.
(define-condition c1 (cpl:plan-failure) ((o :initarg :o :reader c1-o)
                                        (p :initarg :p :initform :dflt :reader c1-p)))
(let* ((b (sym-bool 'b))
       (r (cpl:with-failure-handling ((c1 (e) (return (list (c1-p e) (c1-o e)))))
            (if b (cpl:fail 'c1) (cpl:fail 'c1 :o :given)))))
  (assert (equal r '(:dflt :given))))
