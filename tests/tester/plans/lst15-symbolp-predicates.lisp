; symbolp of nil, t, keywords; listp of a list
(let ((b (sym-bool 'b)))
  (assert (symbolp b) () "nil and t are symbols")
  (assert (symbolp :k) () "keyword")
  (assert (not (symbolp "s")) () "string")
  (assert (not (numberp 'a)) () "numberp"))
