; (1+ nil) from a function whose lookup fails
(defun lookup (k) (if (= k 0) 10 nil))
(let ((k (sym-int 'k 0 1)))
  (assert (= (1+ (lookup k)) 11) () "found"))
