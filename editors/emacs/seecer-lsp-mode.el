;;; seecer-lsp-mode.el --- seecer-lsp with lsp-mode  -*- lexical-binding: t; -*-

;; SPDX-License-Identifier: MIT

;;; Commentary:

;; Registers seecer-lsp with lsp-mode for `lisp-mode' buffers.  Loaded by seecer.el once
;; lsp-mode is.

;;; Code:

(require 'lsp-mode)
(require 'seecer)

(add-to-list 'lsp-language-id-configuration '(lisp-mode . "commonlisp"))

(defun seecer-lsp-mode--send-settings ()
  "Send the settings to every running seecer server."
  (dolist (ws (lsp--session-workspaces (lsp-session)))
    (when (eq (lsp--client-server-id (lsp--workspace-client ws)) 'seecer)
      (with-lsp-workspace ws
        (lsp-notify "workspace/didChangeConfiguration"
                    (list :settings (list :seecer (seecer-settings))))))))

(add-hook 'seecer-settings-changed-hook #'seecer-lsp-mode--send-settings)

(lsp-register-client
 (make-lsp-client
  :new-connection (lsp-stdio-connection (lambda () (seecer-server-command)))
  :major-modes '(lisp-mode)
  :server-id 'seecer
  :initialization-options (lambda () (list :seecer (seecer-settings)))
  :notification-handlers
  (let ((h (make-hash-table :test #'equal)))
    (puthash "seecer/status"
             (lambda (_workspace params) (seecer--handle-status (seecer--plist params))) h)
    h)
  :action-handlers
  (let ((h (make-hash-table :test #'equal)))
    (puthash "seecer.showCounterexample"
             (lambda (action)
               (let ((a (seecer--plist action)))
                 (seecer--display-counterexample
                  (seecer--request :workspace/executeCommand
                                   (list :command "seecer.showCounterexample"
                                         :arguments (plist-get a :arguments))))))
             h)
    (puthash "seecer.copyCounterexampleAsTest"
             (lambda (action)
               (let ((a (seecer--plist action)))
                 (seecer--copy-as-test
                  (seecer--request :workspace/executeCommand
                                   (list :command "seecer.copyCounterexampleAsTest"
                                         :arguments (plist-get a :arguments))))))
             h)
    h)))

(provide 'seecer-lsp-mode)
;;; seecer-lsp-mode.el ends here
