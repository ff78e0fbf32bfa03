; expect: violated
;; CRAM runs a def-cram-function as a task of the running plan; called while no plan runs it
;; signals a type-error (real CRAM: "The value NIL is not of type
;; CRAM-LANGUAGE-IMPLEMENTATION:TASK-TREE-NODE"), also from a defun called at top level.
(def-cram-function cf (x) "doc" (declare (ignorable x)) (* 2 x))
(defun via (x) (cf x))
(def-top-level-cram-function tl (x) (cf x))
(let ((a (sym-int 'a 0 3)))
  (assert (= (tl a) (* 2 a)) () "inside a plan: fine")
  (when (= a 2)
    (assert (= (via a) 4) () "outside a plan: type-error first")))
