; expect: violated
;; The reader upcases as SBCL's does: NFKC, then only characters with a one-to-one case pair
;; (ß, ı and ς stay; ǆ is DŽ, two characters; ﬁ is FI); escaped characters stay as written.
(let ((k (sym-int 'k 0 1)))
  (assert (not (eq 'straße 'strasse)) () "ß is no SS")
  (assert (eq 'straße 'STRAßE) () "ß stays")
  (assert (string= (format nil "~a" 'straße) "STRAßE") () "ß printed")
  (assert (string= (format nil "~a" 'ǆ) (format nil "~a~a" #\D #\Ž)) () "dž")
  (assert (eq 'ǅx 'DŽX) () "titlecase dž")
  (assert (eq 'ﬁle 'FILE) () "fi ligature")
  (assert (string= (format nil "~a ~a ~a" 'ÿ 'ı 'ς) "Ÿ ı ς") () "one-to-one pairs only")
  (assert (eq 'µ 'Μ) () "micro sign is mu")
  (assert (eq '|ǆ| '|ǆ|) () "escaped")
  (assert (not (eq '|ǆ| 'ǆ)) () "escaped is not folded")
  (assert (string= (format nil "~a" (if (= k 0) 'éa 'ÉB)) (if (= k 0) "ÉA" "ÉB")) () "é")
  (assert (eq 'straße 'strasse) () "this one fails"))
