; expect: violated
;; catch/throw: dynamic tags (evaluated), the innermost matching catch wins, throws cross
;; function calls (and unwind the callee's special bindings), a catch that does not match
;; passes the throw on, the value of a normal exit, an uncaught throw is an error.
(defun early-thrower () (throw 'early 1))
(defvar *early* (catch 'early (early-thrower)))   ; a throw in the first top-level form
(defvar *depth* 0)
(defun search-for (n limit)
  (let ((*depth* (+ *depth* 1)))
    (when (>= n limit) (throw 'found n))
    (search-for (+ n 1) limit)))
(defun inner (k)
  (catch 'other
    (when (= k 1) (throw 'done :one))
    (when (= k 2) (throw 'other :two))
    :none))
(let* ((k (sym-int 'k 0 3))
       (tag (if (= k 3) 'done 'found)))
  (assert (= (catch 'found (search-for 0 k)) k) () "throw across calls")
  (assert (= *depth* 0) () "special bindings unwound")
  (assert (= *early* 1) () "defvar caught the early throw")
  (assert (eq (catch 'done (inner k)) (case k (1 :one) (2 :two) (t :none))) () "innermost matching catch")
  (assert (eql (catch tag (catch 'x (throw tag 7)) 8) 7) () "dynamic tag")
  (assert (eq (catch 'a (list 1) :normal) :normal) () "normal exit value")
  (when (= k 2)
    (throw 'nobody k)))
