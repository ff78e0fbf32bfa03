; tester: unsupported
; &key with an explicit keyword name ((:where place) default)
(defun go-to (&key ((:where place) :kitchen))
  place)
(let ((b (sym-bool 'b)))
  (assert (eq (go-to) :kitchen) () "default")
  (assert (eq (go-to :where (if b :hall :door)) (if b :hall :door)) () "explicit keyword"))
