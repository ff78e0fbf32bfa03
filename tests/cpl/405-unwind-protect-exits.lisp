; expect: verified
; Nested unwind-protect with cleanups containing unwind-protect: every exit (normal,
; throw, return-from through several levels) runs each cleanup once, innermost first.
(defvar *log* nil)
(defun f (k)
  (block outer
    (block inner
      (unwind-protect
           (unwind-protect
                (progn (when (= k 0) (return-from outer 'o))
                       (when (= k 1) (return-from inner 'i))
                       (when (= k 2) (throw 'x 't))
                       'n)
             (unwind-protect (push 'c1 *log*)
               (push 'c1b *log*)))
        (unwind-protect (when (= k 3) (return-from outer 'from-cleanup))
          (push 'c2 *log*))))))
(let ((a (sym-int 'a 0 4)))
  (let ((r (catch 'x (f a))))
    (assert (equal (list r (reverse *log*))
                   (case a
                     (0 (list 'o '(c1 c1b c2)))
                     (1 (list 'i '(c1 c1b c2)))
                     (2 (list t '(c1 c1b c2)))
                     (3 (list 'from-cleanup '(c1 c1b c2)))
                     (t (list 'n '(c1 c1b c2)))))
            () "cleanups once each")))
