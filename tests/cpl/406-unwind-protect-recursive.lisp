; expect: violated
; A recursive function whose unwind-protect cleanup calls it again: each activation has its
; own exit selector; a throw out of a cleanup abandons the exit in progress (return-from).
(defvar *log* nil)
(defun r (n k)
  (block b
    (unwind-protect
         (progn (when (= n k) (return-from b (list 'ret n)))
                (when (= n 0) (throw 'done (list 'thrown k)))
                (list 'normal n))
      (push n *log*)
      (when (and (> n 0) (= (mod n 2) 0)) (r (- n 2) k)))))
(let ((k (sym-int 'k 0 3)))
  (let ((v (catch 'done (r 2 k))))
    (assert (equal (list v (reverse *log*))
                   (case k
                     (0 '((normal 2) (2 0)))
                     (1 '((thrown 1) (2 0)))
                     (2 '((thrown 2) (2 0)))
                     (t '((thrown 3) (2 0)))))
            () "each activation's cleanup continues its own exit")
    (assert (/= k 0) () "k is not 0")))
