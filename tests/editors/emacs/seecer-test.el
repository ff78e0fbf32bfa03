;;; seecer-test.el --- ERT: seecer.el with eglot against the real seecer-lsp  -*- lexical-binding: t; -*-

;; Run: SEECER_LSP=/path/to/seecer-lsp emacs -Q --batch -l tests/editors/emacs/seecer-test.el
;;        -f ert-run-tests-batch-and-exit
;; Opens a copy of examples/wumpus/slalom-faulty.lisp, waits for the violation's diagnostic,
;; shows the counterexample world, fixes the plan as a user types and waits for the
;; diagnostics to clear.

(require 'package)
;; Debian's elpa-eglot (Emacs 28) lives here; `emacs -Q' does not look there by itself.
(add-to-list 'package-directory-list "/usr/share/emacs/site-lisp/elpa")
(package-initialize)

(defconst seecer-test--root
  (expand-file-name "../../.." (file-name-directory (or load-file-name buffer-file-name))))
(add-to-list 'load-path (expand-file-name "editors/emacs" seecer-test--root))

(require 'ert)
(require 'eglot)
(require 'seecer)

(defconst seecer-test--timeout 120 "Seconds to wait for the server at each step.")

(defun seecer-test--wait (what pred)
  "Wait until PRED returns non-nil (its value), at most `seecer-test--timeout' s."
  (let ((deadline (+ (float-time) seecer-test--timeout)) v)
    (while (and (not (setq v (funcall pred))) (< (float-time) deadline))
      (accept-process-output nil 0.1))
    (or v (ert-fail (format "timed out waiting for %s" what)))))

(defun seecer-test--errors ()
  "This buffer's Flymake errors, as (LINE . MESSAGE), sorted."
  (flymake-start)
  (sort (cl-loop for d in (flymake-diagnostics (point-min) (point-max))
                 when (memq (flymake-diagnostic-type d) '(:error eglot-error))
                 collect (cons (line-number-at-pos (flymake-diagnostic-beg d))
                               (flymake-diagnostic-text d)))
        (lambda (a b) (< (car a) (car b)))))

(defun seecer-test--result (server)
  "The `seecer/verificationResult' of this buffer's latest version.
Asked asynchronously: a synchronous `jsonrpc-request' leaves the messages that
arrive with its answer unread until the server sends more (jsonrpc 1.0 throws
out of its process filter), and the final diagnostics come with the answer."
  (eglot--signal-textDocument/didChange)
  (let ((answer nil))
    (jsonrpc-async-request server :seecer/verificationResult
                           (list :textDocument (list :uri (seecer--buffer-uri)))
                           :success-fn (lambda (r) (setq answer (list r)))
                           :timeout seecer-test--timeout)
    (car (seecer-test--wait "seecer/verificationResult" (lambda () answer)))))

(ert-deftest seecer-faulty-slalom-then-fixed ()
  (let* ((dir (make-temp-file "seecer-emacs-" t))
         (plan (expand-file-name "wumpus/slalom-faulty.lisp" dir))
         (seecer-set '(("world-size" . "4") ("pit-count" . "1")))
         (eglot-sync-connect t)
         (buf nil))
    (unwind-protect
        (progn
          (copy-directory (expand-file-name "examples/wumpus" seecer-test--root)
                          (expand-file-name "wumpus" dir))
          (setq buf (find-file-noselect plan))
          (with-current-buffer buf
            (should (eq major-mode 'lisp-mode))
            ;; As M-x eglot does, without its prompts.
            (apply #'eglot (eglot--guess-contact))
            (let ((server (seecer-test--wait "the server" #'eglot-current-server)))
              (should (cl-typep server 'seecer-eglot-server))
              ;; 1. The faulty plan: violated, the error at the plan's form on the failing
              ;;    path (go-home's (step-forward), line 12; the assert is in the model).
              (should (equal (plist-get (seecer-test--result server) :verdict) "violated"))
              ;; Others are reached there too (the live Wumpus), and at climb-out (line 14).
              (let ((errors (seecer-test--wait "the violation's diagnostic" #'seecer-test--errors)))
                (should (cl-find-if (lambda (e) (and (= (car e) 12) (string-match-p "walked into a pit" (cdr e))))
                                    errors)))
              ;; The mode line, from seecer/status.
              (seecer-test--wait "seecer/status violated"
                                 (lambda () (equal (plist-get seecer--status :state) "violated")))
              (should (string-match-p "violation" (seecer-mode-line-string)))
              ;; 2. The counterexample world at the diagnostic.
              (goto-char (point-min))
              (forward-line 11)
              (back-to-indentation)
              (let ((cx (seecer-show-counterexample)))
                (with-current-buffer cx
                  (should (equal (buffer-name) "*seecer counterexample*"))
                  (let ((text (buffer-string)))
                    (should (string-match-p "the agent walked into \\(a pit\\|the live Wumpus\\)" text))
                    (should (string-match-p (regexp-quote "+----+----+----+----+\n") text)) ; the 4×4 grid
                    (should (string-match-p (regexp-quote "| W") text))      ; the Wumpus
                    (should (string-match-p "@" text))                       ; the agent
                    (should (string-match-p "walk → " text)))))              ; the trace
              ;; The server's code action at the diagnostic runs the same command.
              (kill-buffer "*seecer counterexample*")
              (let* ((actions (jsonrpc-request
                               server :textDocument/codeAction
                               (list :textDocument (list :uri (seecer--buffer-uri))
                                     :range (list :start (list :line 11 :character 4)
                                                  :end (list :line 11 :character 4))
                                     :context
                                     (list :diagnostics
                                           (vconcat
                                            (mapcar (lambda (d) (alist-get 'eglot-lsp-diag (flymake-diagnostic-data d)))
                                                    (flymake-diagnostics (line-beginning-position)
                                                                         (line-end-position))))))))
                     (show (cl-find-if (lambda (a) (string-prefix-p "Show counterexample world: " (plist-get a :title)))
                                       actions))
                     (cmd (or (plist-get show :command) show)))
                (should show)
                (eglot-execute-command server (plist-get cmd :command) (plist-get cmd :arguments))
                (should (get-buffer "*seecer counterexample*"))
                (with-current-buffer "*seecer counterexample*"
                  (should (string-match-p (regexp-quote "+----+----+----+----+\n") (buffer-string))))
                ;; "Copy counterexample as a test": the world's forms on the kill ring.
                (let* ((copy (cl-find-if (lambda (a) (string-prefix-p "Copy counterexample as a test: " (plist-get a :title)))
                                         actions))
                       (cmd (or (plist-get copy :command) copy)))
                  (should copy)
                  (setq kill-ring nil)
                  (eglot-execute-command server (plist-get cmd :command) (plist-get cmd :arguments))
                  (should (stringp (car kill-ring)))
                  (should (string-match-p "wumpus-x" (car kill-ring)))
                  ;; M-x seecer-copy-counterexample-as-test (the violation at point).
                  (let ((text (seecer-copy-counterexample-as-test)))
                    (should (string-match-p "wumpus-x" text))
                    (should (equal text (car kill-ring))))))
              ;; 3. The fix, typed: turn each walked direction around (as slalom.lisp does).
              (goto-char (point-min))
              (search-forward "(reverse *path*)")
              (replace-match "*path*" t t)
              (search-forward "(face d)")
              (backward-char 2)
              (delete-char 1)
              (insert "(mod (+ d 2) 4)")
              (should (equal (plist-get (seecer-test--result server) :verdict) "verified"))
              (seecer-test--wait "the diagnostics to clear" (lambda () (null (seecer-test--errors))))
              (seecer-test--wait "seecer/status verified"
                                 (lambda () (equal (plist-get seecer--status :state) "verified")))
              (should (string-match-p "verified" (seecer-mode-line-string)))
              ;; M-x seecer-verify: verifies again, and stays verified.
              (seecer-verify)
              (should (equal (plist-get (seecer-test--result server) :verdict) "verified"))
              ;; A changed setting is sent to the server (workspace/didChangeConfiguration).
              (let ((old seecer-max-paths) (sent nil))
                (cl-letf* ((notify (symbol-function 'jsonrpc-notify))
                           ((symbol-function 'jsonrpc-notify)
                            (lambda (conn method params)
                              (when (and (eq conn server) (eq method :workspace/didChangeConfiguration))
                                (push params sent))
                              (funcall notify conn method params))))
                  (unwind-protect
                      (customize-set-variable 'seecer-max-paths 1)
                    (customize-set-variable 'seecer-max-paths old)))
                (should (equal (mapcar #'json-encode sent)
                               '("{\"settings\":{\"seecer\":{\"timeoutSeconds\":10,\"set\":{\"world-size\":\"4\",\"pit-count\":\"1\"},\"verify\":\"onChange\"}}}"
                                 "{\"settings\":{\"seecer\":{\"maxPaths\":1,\"timeoutSeconds\":10,\"set\":{\"world-size\":\"4\",\"pit-count\":\"1\"},\"verify\":\"onChange\"}}}")))
                ;; The server still answers after it.
                (should (plist-get (seecer-test--result server) :verdict))))))
      (when (buffer-live-p buf)
        (with-current-buffer buf
          (when (eglot-current-server)
            (ignore-errors (eglot-shutdown (eglot-current-server))))
          (set-buffer-modified-p nil))
        (kill-buffer buf))
      (delete-directory dir t))))

(ert-deftest seecer-settings-encode-as-the-contract-says ()
  (let ((seecer-max-paths 500) (seecer-timeout-seconds 3)
        (seecer-set '(("*world-size*" . "5") ("pit-count" . 2))) (seecer-verify "onSave"))
    (should (equal (json-encode (seecer-settings))
                   "{\"maxPaths\":500,\"timeoutSeconds\":3,\"set\":{\"world-size\":\"5\",\"pit-count\":\"2\"},\"verify\":\"onSave\"}")))
  (let ((seecer-max-paths nil) (seecer-set nil))
    (should (equal (json-encode (seecer-settings))
                   "{\"timeoutSeconds\":10,\"set\":{},\"verify\":\"onChange\"}"))))

(defun seecer-test--fixture (name)
  "The counterexample text of the recorded result NAME (editors/vscode/test/fixtures)."
  (let* ((json-object-type 'plist) (json-array-type 'vector) (json-false :json-false)
         (result (json-read-file (expand-file-name (concat "editors/vscode/test/fixtures/" name)
                                                   seecer-test--root))))
    (with-temp-buffer
      (seecer-insert-counterexample result)
      (buffer-string))))

(ert-deftest seecer-counterexample-buffer-from-a-recorded-result ()
  ;; Recorded from seecer-lsp.
  (let ((text (seecer-test--fixture "counterexample.json")))
    (should (string-match-p "^assert: the agent walked into a pit$" text))
    (should (string-match-p "wumpus-world.lisp:104:11" text))
    (should (string-match-p "| P@ |" text))
    (should (string-match-p "^  wumpus-x +3$" text)))
  ;; Made from the CLI's JSON: it has the environment state too.
  (let ((text (seecer-test--fixture "counterexample-cli.json")))
    (should (string-match-p "^state at the violation:$" text))
    (should (string-match-p "^  \\*arrow\\* +nil$" text))))

(ert-deftest seecer-mode-line-states ()
  (with-temp-buffer
    (should (null (seecer-mode-line-string)))
    (dolist (c '(((:state "verifying" :paths 120) . " seecer:verifying(120)")
                 ((:state "verified") . " seecer:verified")
                 ((:state "violated" :violations 2) . " seecer:2 violations")
                 ((:state "violated" :violations 1) . " seecer:1 violation")
                 ((:state "incomplete") . " seecer:incomplete")
                 ((:state "stale") . " seecer:stale")))
      (setq seecer--status (car c))
      (should (equal (substring-no-properties (seecer-mode-line-string)) (cdr c))))))

;;; seecer-test.el ends here
