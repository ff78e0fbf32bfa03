;;; Listing 1 of the paper: a let* scope and a conditional. `seecer compile` linearises it to
;;; the IPVL of Listing 7 (with `unlet a` and `unlet b` ending the scope).
(let* ((a 10) (b 12))
  (if (> a 0)
    (* 3 (+ a b))
    (* 3 b)))
