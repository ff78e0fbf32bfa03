; expect: violated
; `format` directives given the wrong kind of argument signal what SBCL signals: `~{` of a
; non-list, `~:{` of a list with a non-list element and `~{~}` with a non-string control are
; type-errors; `~c` of a non-character is a format error (kind `error`).
(let ((k (sym-int 'k 0 4)))
  (case k
    (0 (format nil "~{~a~}" "ab"))
    (1 (format nil "~:{~a~}" '(1 2)))
    (2 (format nil "~{~}" 5 '(1)))
    (3 (format nil "~c" 1))
    (t (assert (string= (format nil "~{~a~}/~c" '(1 2) #\x) "12/x")))))
