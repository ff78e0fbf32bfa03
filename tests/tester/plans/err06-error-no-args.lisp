; error with a plain string containing a tilde directive escaped
(let ((b (sym-bool 'b)))
  (when b (error "100~~ broken")))
