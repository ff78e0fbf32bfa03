; the loop variable after a for-from-to loop: not accessible; but the body sees every value
(let ((hi (sym-int 'hi 0 3)) (s 0))
  (loop for i from 1 upto hi do (setq s (+ s i)))
  (assert (= s (/ (* hi (+ hi 1)) 2)) () "upto")
  (assert (< s 6) () "s small"))
