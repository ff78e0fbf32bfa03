; a special variable bound by let is seen by a called function
(defparameter *speed* 1)
(defun current-speed () *speed*)
(let ((s (sym-int 's 2 4)))
  (let ((*speed* s))
    (assert (= (current-speed) s) () "dynamic binding seen"))
  (assert (= (current-speed) 1) () "restored"))
