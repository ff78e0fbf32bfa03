; expect: violated
; Character names as SBCL reads and prints them (hunt7 004: `#\Vt`, which SBCL prints for
; (code-char 11), did not read back). k picks a check; the last one fails.
(let ((k (sym-int 'k 0 2)))
  (case k
    (0 (assert (equal (list (char-code #\Nul) (char-code #\Null) (char-code #\Soh) (char-code #\Stx) (char-code #\Etx) (char-code #\Eot) (char-code #\Enq) (char-code #\Ack) (char-code #\Bel) (char-code #\Backspace) (char-code #\Bs) (char-code #\Tab) (char-code #\Ht) (char-code #\Newline) (char-code #\Linefeed) (char-code #\Lf) (char-code #\Nl) (char-code #\Vt) (char-code #\Page) (char-code #\Ff) (char-code #\Formfeed) (char-code #\Return) (char-code #\Cr) (char-code #\So) (char-code #\Si) (char-code #\Dle) (char-code #\Dc1) (char-code #\Dc2) (char-code #\Dc3) (char-code #\Dc4) (char-code #\Nak) (char-code #\Syn) (char-code #\Etb) (char-code #\Can) (char-code #\Em) (char-code #\Sub) (char-code #\Esc) (char-code #\Escape) (char-code #\Altmode) (char-code #\Fs) (char-code #\Gs) (char-code #\Rs) (char-code #\Us) (char-code #\Space) (char-code #\Sp) (char-code #\Rubout) (char-code #\Del) (char-code #\Delete) (char-code #\U41) (char-code #\U+41) (char-code #\u+00e9) (char-code #\U1F600))
                      '(0 0 1 2 3 4 5 6 7 8 8 9 9 10 10 10 10 11 12 12 12 13 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 27 27 28 29 30 31 32 32 127 127 127 65 65 233 128512))))
    (1 (assert (string= (format nil "~s" (code-char 11)) "#\\Vt")))
    (t (assert (char= #\Vt #\Page) () "Vt is not Page"))))
