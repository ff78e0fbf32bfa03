; tester: reject
; malformed let bindings
(let ((x 1 2))
  x)
