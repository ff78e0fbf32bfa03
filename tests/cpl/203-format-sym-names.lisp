; expect: violated
;; Computed sym names: lower case like written ones, whatever case `format` printed them in
;; ("PIT-x" from ~a of a symbol is "pit-x"); counterexamples replay in SBCL under these names.
(let ((w (sym-int (format nil "~a-x" 'pit) 0 2)))
  (dotimes (i 2)
    (let ((p (sym-int (format nil "pit-~a-~:@(y~)" i) 0 1)))
      (assert (or (= p 0) (/= w i)) () "pit at wumpus"))))
