; expect: violated
;; Nested non-local exits: a throw through two unwind-protects runs both cleanups innermost
;; first; a throw from a cleanup replaces the throw in flight; a catch inside a cleanup does
;; not catch the outer throw; return-from out of a catch; a throw out of dolist and a local
;; function; special bindings restored on every exit.
(defvar *log* nil)
(defvar *level* 0)
(defun deep (k)
  (let ((*level* 1))
    (unwind-protect
         (unwind-protect
              (progn (when (= k 0) (throw 'top :deep)) :no-throw)
           (push :inner *log*))
      (push :outer *log*))))
(defun replaced (k)
  (catch 'second
    (unwind-protect (throw 'first :first)
      (when (= k 1) (throw 'second :second)))))
(defun find-in (items want)
  (flet ((check (x) (when (eql x want) (throw 'hit x))))
    (catch 'hit
      (dolist (x items :none)
        (let ((*level* 5))
          (check x))))))
(defun early-out ()
  (block outer
    (catch 'c (return-from outer :returned))
    :not-here))
(let ((k (sym-int 'k 0 2)))
  (assert (eq (catch 'top (deep k)) (if (= k 0) :deep :no-throw)) () "deep value")
  (assert (equal *log* '(:outer :inner)) () "cleanups innermost first")
  (assert (= *level* 0) () "level restored")
  (assert (eq (catch 'first (replaced k)) (if (= k 1) :second :first)) () "replaced throw")
  (assert (eql (find-in '(1 2 3) (+ k 1)) (+ k 1)) () "found")
  (assert (eq (find-in '(1 2 3) 9) :none) () "not found")
  (assert (= *level* 0) () "level restored after dolist")
  (assert (eq (early-out) :returned) () "return-from out of a catch")
  (assert (/= k 2) () "k is not 2"))
