; expect: violated
(let ((a (sym-int 'a 0 1)))
  (when (= a 1) (+ a *never-defined*)))
