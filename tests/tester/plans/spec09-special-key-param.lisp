; tester: unsupported
; a special bound as a &key parameter with an explicit keyword name
(defparameter *mode* :slow)
(defun mode () *mode*)
(defun run (&key ((:mode *mode*) :fast)) (mode))
(assert (eq (run) :fast) () "key binds special")
(assert (eq (mode) :slow) () "restored")
