; expect: violated
;; unwind-protect: the cleanup runs on a normal exit, on return-from/return through it, and on
;; a throw through it (also from a called function); its value is the protected form's; the
;; cleanup sees the variables outside it.
(defvar *log* nil)
(defun risky (k)
  (unwind-protect
       (progn (when (= k 1) (throw 'out :thrown)) :fine)
    (push :risky-cleanup *log*)))
(defun early (k)
  (let ((x :outer))
    (unwind-protect
         (let ((x :inner))
           (when (= k 2) (return-from early x))
           :late)
      (push x *log*))))
(let ((k (sym-int 'k 0 3)))
  (assert (eq (catch 'out (risky k)) (if (= k 1) :thrown :fine)) () "value")
  (assert (eq (first *log*) :risky-cleanup) () "cleanup ran")
  (assert (eq (early k) (if (= k 2) :inner :late)) () "return-from value")
  (assert (eq (first *log*) :outer) () "cleanup saw the outer x")
  (setq *log* nil)
  (dotimes (i 3)
    (unwind-protect (when (= i k) (return)) (push i *log*)))
  (assert (= (length *log*) (min 3 (+ k 1))) () "return through unwind-protect in a loop")
  (assert (= k 3) () "k is 3"))
