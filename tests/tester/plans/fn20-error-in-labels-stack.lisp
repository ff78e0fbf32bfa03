; an error inside a labels function: the stack names the local function
(defun walk (n)
  (labels ((step-once (k) (if (> k 2) (error "fell at ~a" k) (step-once (+ k 1)))))
    (step-once n)))
(let ((n (sym-int 'n 0 5)))
  (when (> n 3) (walk n)))
