;;; seecer-eglot.el --- seecer-lsp with eglot  -*- lexical-binding: t; -*-

;; SPDX-License-Identifier: MIT

;;; Commentary:

;; Registers seecer-lsp with eglot for `lisp-mode' buffers.  Loaded by seecer.el once eglot
;; is (eglot 1.9 from Debian's elpa-eglot on Emacs 28, or the eglot built into Emacs 29+).

;;; Code:

(require 'cl-lib)
(require 'eglot)
(require 'seecer)

(defclass seecer-eglot-server (eglot-lsp-server) ()
  :documentation "seecer-lsp, for its notifications and commands.")

(cl-defmethod eglot-initialization-options ((_server seecer-eglot-server))
  (list :seecer (seecer-settings)))

(cl-defmethod eglot-handle-notification
  ((_server seecer-eglot-server) (_method (eql seecer/status)) &rest params)
  (seecer--handle-status params))

(defun seecer-eglot--show (server command arguments)
  "Run COMMAND with ARGUMENTS on SERVER and show what it returns.
The counterexample world, or for the copy command the text on the kill ring."
  (let ((result (seecer--request :workspace/executeCommand
                                 (list :command command :arguments arguments) server)))
    (if (equal command "seecer.copyCounterexampleAsTest")
        (seecer--copy-as-test result)
      (seecer--display-counterexample result))))

(defconst seecer-eglot--client-commands
  '("seecer.showCounterexample" "seecer.copyCounterexampleAsTest")
  "The server's commands whose result the client shows.")

;; The server's code action "Show counterexample world" runs this command: show its result.
;; eglot 1.9 up to Emacs 29's call `eglot-execute-command'; newer eglot calls `eglot-execute'.
(cl-defmethod eglot-execute-command ((server seecer-eglot-server) command arguments)
  (if (member command seecer-eglot--client-commands)
      (seecer-eglot--show server command arguments)
    (cl-call-next-method)))

(when (and (fboundp 'eglot-execute) (cl-generic-p 'eglot-execute))
  (cl-defmethod eglot-execute ((server seecer-eglot-server) action)
    (if (member (plist-get action :command) seecer-eglot--client-commands)
        (seecer-eglot--show server (plist-get action :command) (plist-get action :arguments))
      (cl-call-next-method))))

(defun seecer-eglot-contact (&optional _interactive)
  "The eglot contact of seecer-lsp: the server class and its command line."
  (cons 'seecer-eglot-server (seecer-server-command)))

(defun seecer-eglot--send-settings ()
  "Send the settings to every running seecer server."
  (let ((params (list :settings (list :seecer (seecer-settings)))))
    (maphash (lambda (_project servers)
               (dolist (s servers)
                 (when (and (cl-typep s 'seecer-eglot-server) (jsonrpc-running-p s))
                   (jsonrpc-notify s :workspace/didChangeConfiguration params))))
             eglot--servers-by-project)))

(add-hook 'seecer-settings-changed-hook #'seecer-eglot--send-settings)
(add-to-list 'eglot-server-programs '(lisp-mode . seecer-eglot-contact))

(provide 'seecer-eglot)
;;; seecer-eglot.el ends here
