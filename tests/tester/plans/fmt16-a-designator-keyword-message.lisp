; a violated assert whose message cannot be computed: the error message with format args
(let ((x (sym-int 'x 0 3)))
  (when (> x 1)
    (error "too far: ~a steps, dir ~s, ~a" x :left (list x 'up))))
