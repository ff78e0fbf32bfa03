; return-from a block from inside a labels function
(let ((k (sym-int 'k 0 3)))
  (assert (eql (block search
                 (labels ((try (i) (when (< i 3) (when (= i k) (return-from search i)) (try (+ i 1)))))
                   (try 0))
                 :none)
               (if (< k 3) k :none))
          () "block from labels"))
