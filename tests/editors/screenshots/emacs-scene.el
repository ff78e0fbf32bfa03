;;; emacs-scene.el --- The Emacs scene of the README's screenshot (run by screenshots.sh)  -*- lexical-binding: t; -*-
;; In `emacs -nw' under tmux: opens $SEECER_SCENE_PLAN, and with $SEECER_LSP starts eglot,
;; waits for the violation and runs `seecer-show-counterexample' at it; without a server it
;; shows the recorded result $SEECER_SCENE_RESULT.
(require 'package)
(add-to-list 'package-directory-list "/usr/share/emacs/site-lisp/elpa")
(package-initialize)
(add-to-list 'load-path (expand-file-name "../../../editors/emacs" (file-name-directory load-file-name)))
(require 'eglot)
(require 'seecer)
(setq inhibit-startup-screen t)
(menu-bar-mode -1)
(find-file (getenv "SEECER_SCENE_PLAN"))
(goto-char (point-min))
(forward-line 11)
(back-to-indentation)
(if (getenv "SEECER_LSP")
    (progn
      (setq seecer-set '(("world-size" . "4") ("pit-count" . "1")) eglot-sync-connect t)
      (apply #'eglot (eglot--guess-contact))
      (let ((deadline (+ (float-time) 120)))
        (while (and (< (float-time) deadline) (not (seecer--violation-at-point)))
          (flymake-start)
          (accept-process-output nil 0.2)))
      (seecer-show-counterexample))
  (let ((json-object-type 'plist) (json-array-type 'vector) (json-false :json-false))
    (seecer--display-counterexample (json-read-file (getenv "SEECER_SCENE_RESULT")))))
(let ((w (get-buffer-window "*seecer counterexample*")))
  (when w
    (window-resize w (- 28 (window-height w)))
    (with-selected-window w (goto-char (point-min)) (search-forward "world:" nil t) (recenter 0))))
(message "")
