; expect: violated
(defun g (x &key (scale 2) (offset 0))
  (+ (* x scale) offset))
(let ((x (sym-int 'x -2 2)))
  (assert (= (g x) (* 2 x)) () "defaults")
  (assert (= (g x :offset 1 :scale 3) (+ (* 3 x) 1)) () "keys in any order")
  (assert (>= (g x :scale -1) -1) () "negative scale"))
