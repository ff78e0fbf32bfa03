;;; seecer.el --- Verify CPL robot plans with seecer-lsp  -*- lexical-binding: t; -*-

;; Version: 0.1.0
;; Package-Requires: ((emacs "28.1") (eglot "1.9"))
;; Keywords: languages, lisp, tools
;; SPDX-License-Identifier: MIT

;;; Commentary:

;; seecer verifies plans written in the CRAM Plan Language (a Common Lisp extension).  This
;; package starts its language server `seecer-lsp --stdio' for `lisp-mode' buffers, with
;; eglot (built into Emacs 29; the `eglot' package on Emacs 28) or lsp-mode when it is
;; installed.  A violated assertion is a diagnostic; `seecer-show-counterexample' at one shows
;; the world that makes it fail (for the Wumpus World the grid and the agent's path) in the
;; buffer *seecer counterexample*; `seecer-verify' re-verifies now; the mode line shows the
;; verification state the server reports (`seecer/status').
;;
;; Setup: (add-to-list 'load-path "/path/to/seecer/editors/emacs") (require 'seecer), then
;; M-x eglot (or `eglot-ensure' in `lisp-mode-hook') in a plan.

;;; Code:

(require 'cl-lib)
(require 'subr-x)
(require 'json)
(require 'flymake)
(require 'url-util)

(declare-function eglot-current-server "eglot")
(declare-function jsonrpc-async-request "jsonrpc")
(declare-function lsp-request-async "lsp-mode")
(declare-function jsonrpc-notify "jsonrpc")
(declare-function lsp-cur-line-diagnostics "lsp-diagnostics")
(declare-function lsp--get-buffer-diagnostics "lsp-mode")
(defvar lsp-mode)

;;;; Settings

(defgroup seecer nil
  "Verification of CPL plans with seecer-lsp."
  :group 'tools
  :prefix "seecer-")

(defun seecer--settings-changed (symbol value)
  "Set SYMBOL to VALUE and send the settings to running servers."
  (set-default symbol value)
  (when (featurep 'seecer)
    (seecer--send-settings)))

(defcustom seecer-server-program nil
  "The seecer-lsp binary; nil finds it (see `seecer-server-command')."
  :type '(choice (const :tag "Find it" nil) (file :tag "Program"))
  :group 'seecer)

(defcustom seecer-max-paths nil
  "Stop a verification after this many terminated paths (nil: no bound)."
  :type '(choice (const :tag "No bound" nil) (natnum :tag "Paths"))
  :set #'seecer--settings-changed
  :group 'seecer)

(defcustom seecer-timeout-seconds 10
  "Stop a verification after this many seconds."
  :type 'number
  :set #'seecer--settings-changed
  :group 'seecer)

(defcustom seecer-set nil
  "Initial values of the plan's globals, like `--set NAME=VALUE'.
An alist of (NAME . VALUE) strings, for example
  ((\"world-size\" . \"4\") (\"pit-count\" . \"1\"))."
  :type '(alist :key-type (string :tag "Name") :value-type (string :tag "Value"))
  :set #'seecer--settings-changed
  :group 'seecer)

(defcustom seecer-verify "onChange"
  "When the server verifies a plan."
  :type '(choice (const "onChange") (const "onSave") (const "off"))
  :set #'seecer--settings-changed
  :group 'seecer)

(defun seecer-settings ()
  "The server's settings, a plist that encodes as the JSON object `seecer'."
  (append
   (when (and (integerp seecer-max-paths) (> seecer-max-paths 0))
     (list :maxPaths seecer-max-paths))
   (list :timeoutSeconds seecer-timeout-seconds
         ;; `--set' names without earmuffs; an empty alist must still encode as {}.
         :set (let ((h (make-hash-table :test #'equal)))
                (dolist (kv seecer-set h)
                  (puthash (string-trim (format "%s" (car kv)) "\\*" "\\*")
                           (format "%s" (cdr kv)) h)))
         :verify seecer-verify)))

(defun seecer-server-command (&optional dir)
  "The server's command line.
The program is `seecer-server-program', else $SEECER_LSP, else
target/release/seecer-lsp of a seecer checkout above DIR (default:
`default-directory'), else seecer-lsp on PATH."
  (let* ((dir (or dir default-directory))
         (checkout (locate-dominating-file
                    dir (lambda (d) (file-executable-p (expand-file-name "target/release/seecer-lsp" d)))))
         (program (or seecer-server-program
                      (let ((env (getenv "SEECER_LSP"))) (and env (not (string= env "")) env))
                      (and checkout (expand-file-name "target/release/seecer-lsp" checkout))
                      (executable-find "seecer-lsp"))))
    (unless program
      (user-error "seecer: no seecer-lsp found (set `seecer-server-program' or put it on PATH)"))
    (list program "--stdio")))

;;;; Mode line

(defvar-local seecer--status nil
  "The last `seecer/status' of this buffer.
A plist (:uri :version :state :paths :violations :message).")

(defun seecer-mode-line-string ()
  "The mode line's text for the current buffer's verification state."
  (when seecer--status
    (let ((state (plist-get seecer--status :state))
          (paths (plist-get seecer--status :paths))
          (n (plist-get seecer--status :violations)))
      (propertize
       (pcase state
         ("verifying" (if (numberp paths) (format " seecer:verifying(%d)" paths) " seecer:verifying"))
         ("verified" " seecer:verified")
         ("violated" (format " seecer:%d violation%s" (or n 1) (if (eql n 1) "" "s")))
         ("incomplete" " seecer:incomplete")
         ("stale" " seecer:stale")
         ("error" " seecer:error")
         ("off" " seecer:off")
         (_ (format " seecer:%s" state)))
       'face (pcase state
               ("verified" 'success)
               ((or "violated" "error") 'error)
               ((or "incomplete" "stale") 'warning)
               (_ 'mode-line))
       'help-echo (plist-get seecer--status :message)))))

(defconst seecer--mode-line-entry '(:eval (seecer-mode-line-string)))
(unless (member seecer--mode-line-entry mode-line-misc-info)
  (push seecer--mode-line-entry mode-line-misc-info))

(defun seecer--uri-to-path (uri)
  "The file name of URI, as the client in use converts it."
  (cond ((fboundp 'eglot-uri-to-path) (funcall 'eglot-uri-to-path uri))
        ((fboundp 'eglot--uri-to-path) (funcall 'eglot--uri-to-path uri))
        ((fboundp 'lsp--uri-to-path) (funcall 'lsp--uri-to-path uri))
        (t (url-unhex-string (string-remove-prefix "file://" uri)))))

(defun seecer--path-to-uri (path)
  "The URI of the file PATH, as the client in use converts it."
  (cond ((fboundp 'eglot-path-to-uri) (funcall 'eglot-path-to-uri path))
        ((fboundp 'eglot--path-to-uri) (funcall 'eglot--path-to-uri path))
        ((fboundp 'lsp--path-to-uri) (funcall 'lsp--path-to-uri path))
        (t (concat "file://" (url-hexify-string (expand-file-name path) url-path-allowed-chars)))))

(defvar-local seecer--asked nil
  "The version whose `seecer/verificationResult' this buffer awaits, or nil.")

(defun seecer--status-of-result (r)
  "The `seecer/status' plist matching the `seecer/verificationResult' R (a plist)."
  (let ((verdict (plist-get r :verdict)))
    (list :uri (plist-get r :uri) :version (plist-get r :version)
          :state (pcase verdict ("unknown" "incomplete") (_ verdict))
          :paths (plist-get r :paths)
          :violations (length (plist-get r :violations)))))

(defun seecer--take-result (buf r)
  "Show the verification result R in BUF's mode line unless a newer state is there."
  (when (buffer-live-p buf)
    (with-current-buffer buf
      (setq seecer--asked nil)
      (let ((r (seecer--plist r)))
        (when (and r (equal (plist-get seecer--status :state) "verifying")
                   (>= (or (plist-get r :version) 0) (or (plist-get seecer--status :version) 0)))
          (setq seecer--status (seecer--status-of-result r))
          (force-mode-line-update))))))

(defun seecer--ask-result ()
  "Ask for this buffer's verification result, which answers when it is done.
The mode line then shows it even if the final `seecer/status' is not read (the
clients leave messages that come with a synchronous request's answer unread)."
  (let ((buf (current-buffer))
        (params (list :textDocument (list :uri (seecer--buffer-uri)))))
    (setq seecer--asked (plist-get seecer--status :version))
    (cond ((seecer--eglot-server)
           (jsonrpc-async-request (seecer--eglot-server) :seecer/verificationResult params
                                  :success-fn (lambda (r) (seecer--take-result buf r))
                                  :error-fn (lambda (_) (seecer--take-result buf nil))
                                  :timeout-fn (lambda () (seecer--take-result buf nil))))
          ((bound-and-true-p lsp-mode)
           (lsp-request-async "seecer/verificationResult" params
                              (lambda (r) (seecer--take-result buf r))
                              :error-handler (lambda (_) (seecer--take-result buf nil)))))))

(defun seecer--handle-status (params)
  "Record a `seecer/status' notification (PARAMS, a plist) in its buffer."
  (when-let* ((uri (plist-get params :uri))
              (buf (find-buffer-visiting (seecer--uri-to-path uri))))
    (with-current-buffer buf
      (setq seecer--status params)
      (when (and (equal (plist-get params :state) "verifying")
                 (not (equal seecer--asked (plist-get params :version))))
        (seecer--ask-result))
      (force-mode-line-update))))

;;;; Talking to the server (eglot or lsp-mode)

(defun seecer--eglot-server ()
  "This buffer's eglot server, or nil."
  (and (fboundp 'eglot-current-server) (eglot-current-server)))

(defcustom seecer-request-timeout 120
  "Seconds to wait for the server's answer to a command."
  :type 'number
  :group 'seecer)

(defun seecer--request (method params &optional server)
  "Send the request METHOD with PARAMS to SERVER; return its result.
SERVER is an eglot server, by default this buffer's (else lsp-mode's).
Asynchronously, waiting here: a synchronous `jsonrpc-request' or `lsp-request'
throws out of the process filter on its answer, which leaves the messages that
came with it (the final diagnostics, `seecer/status') unread."
  (let ((done nil) (result nil) (failure nil)
        (deadline (+ (float-time) seecer-request-timeout)))
    (cond ((setq server (or server (seecer--eglot-server)))
           (jsonrpc-async-request server method params
                                  :success-fn (lambda (r) (setq done t result r))
                                  :error-fn (lambda (e) (setq done t failure e))
                                  :timeout-fn (lambda () (setq done t failure "timed out"))
                                  :timeout seecer-request-timeout))
          ((bound-and-true-p lsp-mode)
           (lsp-request-async (substring (symbol-name method) 1) params
                              (lambda (r) (setq done t result r))
                              :error-handler (lambda (e) (setq done t failure e))))
          (t (user-error "seecer: no language server in this buffer (M-x eglot)")))
    (while (and (not done) (< (float-time) deadline))
      (accept-process-output nil 0.05))
    (cond (failure (error "seecer: %s: %S" method failure))
          ((not done) (error "seecer: %s: no answer in %s s" method seecer-request-timeout))
          (t result))))

(defun seecer--execute (command &rest arguments)
  "Run the server's COMMAND with ARGUMENTS (`workspace/executeCommand')."
  (seecer--request :workspace/executeCommand
                   (list :command command :arguments (vconcat arguments))))

(defun seecer--buffer-uri ()
  "The URI of the file this buffer visits."
  (seecer--path-to-uri (or buffer-file-name (user-error "seecer: the buffer visits no file"))))

(defvar seecer-settings-changed-hook nil
  "Run when a `seecer' setting changed; the backends send it to their servers.")

(defun seecer--send-settings ()
  "Send the settings to every seecer server."
  (run-hooks 'seecer-settings-changed-hook))

;;;###autoload
(defun seecer-verify ()
  "Verify the plan of this buffer now."
  (interactive)
  (seecer--execute "seecer.verifyNow" (list :uri (seecer--buffer-uri)))
  (message "seecer: verifying"))

(defun seecer--diag-data (diag)
  "The LSP `data' of a Flymake DIAG made by eglot, or nil."
  (let ((spec (alist-get 'eglot-lsp-diag (flymake-diagnostic-data diag))))
    (and (listp spec) (plist-get spec :data))))

(defun seecer--violation-at-point ()
  "The (:uri :violation :version) of the violation diagnostic at point.
Else of one on this line, else of the buffer's first.  :version (the entry
version the index is of, which the server checks) only when the data has one."
  (cl-flet ((violation (data) (and (numberp (plist-get data :violation))
                                   (append (list :uri (or (plist-get data :uri) (seecer--buffer-uri))
                                                 :violation (plist-get data :violation))
                                           (and (numberp (plist-get data :version))
                                                (list :version (plist-get data :version)))))))
    (if (seecer--eglot-server)
        (let* ((all (flymake-diagnostics (point-min) (point-max)))
               (near (append (flymake-diagnostics (point))
                             (flymake-diagnostics (line-beginning-position) (line-end-position))
                             (sort all (lambda (a b) (< (flymake-diagnostic-beg a) (flymake-diagnostic-beg b)))))))
          (cl-some (lambda (d) (violation (seecer--diag-data d))) near))
      (when (bound-and-true-p lsp-mode)
        (cl-some (lambda (d) (violation (seecer--plist (if (hash-table-p d) (gethash "data" d) (plist-get d :data)))))
                 (append (lsp-cur-line-diagnostics) (lsp--get-buffer-diagnostics)))))))

(defun seecer--plist (v)
  "V (a hash table from lsp-mode, or a plist) as a plist with keyword keys."
  (if (hash-table-p v)
      (let (acc) (maphash (lambda (k val) (setq acc (plist-put acc (intern (concat ":" k)) val))) v) acc)
    v))

;;;; The counterexample buffer

(defun seecer--value (v)
  "A JSON value V as text."
  (cond ((eq v :json-false) "false")
        ((eq v t) "true")
        ((null v) "null")
        ((stringp v) v)
        (t (format "%s" v))))

(defun seecer--pairs (obj)
  "The (KEY . VALUE) pairs of a decoded JSON object OBJ (plist or hash table)."
  (cond ((hash-table-p obj) (let (acc) (maphash (lambda (k v) (push (cons k v) acc)) obj) (nreverse acc)))
        ((listp obj) (cl-loop for (k v) on obj by #'cddr
                              collect (cons (string-remove-prefix ":" (format "%s" k)) v)))))

(defun seecer-insert-counterexample (result)
  "Insert the counterexample RESULT.
RESULT is a `seecer.showCounterexample' result (a plist)."
  (let* ((result (seecer--plist result))
         (v (seecer--plist (plist-get result :violation)))
         (range (seecer--plist (plist-get v :range)))
         (start (seecer--plist (plist-get range :start))))
    (insert (propertize (format "%s: %s" (or (plist-get v :kind) "violation") (or (plist-get v :message) ""))
                        'face 'error)
            "\n")
    (when (plist-get v :uri)
      (insert (format "  at %s%s\n" (seecer--uri-to-path (plist-get v :uri))
                      (if start (format ":%d:%d" (1+ (plist-get start :line)) (1+ (plist-get start :character))) ""))))
    (insert "\n")
    (let ((text (plist-get result :text)))
      (if (and (stringp text) (not (string-empty-p text)))
          (insert text (if (string-suffix-p "\n" text) "" "\n"))
        ;; No text: the numbered trace.
        (insert "trace:\n")
        (seq-doseq (step (plist-get result :trace))
          (let ((step (seecer--plist step)))
            (insert (format "  %3s  %s\n" (plist-get step :step) (plist-get step :text)))))))
    (dolist (section `(("counterexample" . ,(plist-get result :world))
                       ("state at the violation" . ,(plist-get result :state))))
      (when-let ((pairs (seecer--pairs (cdr section))))
        (insert "\n" (propertize (concat (car section) ":") 'face 'bold) "\n")
        (dolist (kv pairs)
          (insert (format "  %-16s %s\n" (car kv) (seecer--value (cdr kv)))))))))

(defun seecer--copy-as-test (result)
  "Put the text of RESULT (a `seecer.copyCounterexampleAsTest' result) on the kill ring."
  (let ((text (plist-get (seecer--plist result) :text)))
    (unless (stringp text) (user-error "seecer: the server has no counterexample for this violation"))
    (kill-new text)
    (message "seecer: the counterexample is on the kill ring, as forms that pin its world")
    text))

;;;###autoload
(defun seecer-copy-counterexample-as-test ()
  "Put the counterexample at point on the kill ring, as forms that pin its world."
  (interactive)
  (seecer--copy-as-test
   (seecer--execute "seecer.copyCounterexampleAsTest"
                    (or (seecer--violation-at-point) (user-error "seecer: no violation here")))))

(define-derived-mode seecer-counterexample-mode special-mode "seecer-cx"
  "The world of a counterexample, as `seecer-show-counterexample' shows it.")

;;;###autoload
(defun seecer-show-counterexample ()
  "Show the world of the violation at point in the buffer *seecer counterexample*."
  (interactive)
  (let* ((at (or (seecer--violation-at-point) (user-error "seecer: no violation here")))
         (result (seecer--execute "seecer.showCounterexample" at)))
    (seecer--display-counterexample result)))

(defun seecer--display-counterexample (result)
  "Show RESULT (a `seecer.showCounterexample' result) in *seecer counterexample*.
Return the buffer."
  (unless result (user-error "seecer: the server has no counterexample for this violation"))
  (let ((buf (get-buffer-create "*seecer counterexample*")))
    (with-current-buffer buf
      (let ((inhibit-read-only t))
        (erase-buffer)
        (seecer-counterexample-mode)
        (seecer-insert-counterexample result)
        (goto-char (point-min))))
    (display-buffer buf)
    buf))

(provide 'seecer)

;; The backends, loaded with the client they extend (after `provide': they require seecer).
(with-eval-after-load 'eglot (require 'seecer-eglot))
(with-eval-after-load 'lsp-mode (require 'seecer-lsp-mode))

;;; seecer.el ends here
