;;; seecer-lsp-mode-test.el --- ERT: seecer.el with lsp-mode against the real seecer-lsp  -*- lexical-binding: t; -*-

;; Run: SEECER_LSP=/path/to/seecer-lsp emacs -Q --batch -l tests/editors/emacs/seecer-lsp-mode-test.el
;;        -f ert-run-tests-batch-and-exit
;; As seecer-test.el, with lsp-mode (Debian's elpa-lsp-mode) instead of eglot.

(require 'package)
(add-to-list 'package-directory-list "/usr/share/emacs/site-lisp/elpa")
(package-initialize)

(defconst seecer-lsp-test--root
  (expand-file-name "../../.." (file-name-directory (or load-file-name buffer-file-name))))
(add-to-list 'load-path (expand-file-name "editors/emacs" seecer-lsp-test--root))

(require 'ert)
(require 'lsp-mode)
(require 'seecer)

(defconst seecer-lsp-test--timeout 120)

(defun seecer-lsp-test--wait (what pred)
  (let ((deadline (+ (float-time) seecer-lsp-test--timeout)) v)
    (while (and (not (setq v (funcall pred))) (< (float-time) deadline))
      (accept-process-output nil 0.1))
    (or v (ert-fail (format "timed out waiting for %s" what)))))

(defun seecer-lsp-test--errors ()
  (flymake-start)
  (cl-loop for d in (flymake-diagnostics (point-min) (point-max))
           when (eq (flymake-diagnostic-type d) :error)
           collect (cons (line-number-at-pos (flymake-diagnostic-beg d)) (flymake-diagnostic-text d))))

(defun seecer-lsp-test--verdict ()
  "The verdict of `seecer/verificationResult', asked asynchronously.
Notifications that arrive with the answer of a synchronous `lsp-request' are
lost or left unread (it throws out of the process filter)."
  (let ((answer nil))
    (lsp-request-async "seecer/verificationResult"
                       (list :textDocument (list :uri (seecer--buffer-uri)))
                       (lambda (r) (setq answer r)))
    (gethash "verdict" (seecer-lsp-test--wait "seecer/verificationResult" (lambda () answer)))))

(ert-deftest seecer-lsp-mode-faulty-slalom-then-fixed ()
  (let* ((dir (file-name-as-directory (make-temp-file "seecer-lsp-mode-" t)))
         (plan (expand-file-name "wumpus/slalom-faulty.lisp" dir))
         (seecer-set '(("world-size" . "4") ("pit-count" . "1")))
         (lsp-session-file (expand-file-name ".lsp-session" dir))
         (lsp-diagnostics-provider :flymake)
         (lsp-enable-file-watchers nil)
         (lsp-response-timeout seecer-lsp-test--timeout)
         (lsp-restart 'ignore)
         (lsp-keep-workspace-alive nil)
         (buf nil))
    (unwind-protect
        (progn
          (copy-directory (expand-file-name "examples/wumpus" seecer-lsp-test--root)
                          (expand-file-name "wumpus" dir))
          (lsp-workspace-folders-add (expand-file-name "wumpus" dir))
          (setq buf (find-file-noselect plan))
          (with-current-buffer buf
            (lsp)
            (seecer-lsp-test--wait "the server"
                                   (lambda () (and (lsp-workspaces)
                                                   (eq (lsp--workspace-status (car (lsp-workspaces))) 'initialized))))
            (should (eq (lsp--client-server-id (lsp--workspace-client (car (lsp-workspaces)))) 'seecer))
            (should (equal (seecer-lsp-test--verdict) "violated"))
            (let ((errors (seecer-lsp-test--wait "the violation's diagnostic" #'seecer-lsp-test--errors)))
              (should (cl-find-if (lambda (e) (and (= (car e) 12) (string-match-p "walked into a pit" (cdr e))))
                                  errors)))
            (seecer-lsp-test--wait "seecer/status violated"
                                   (lambda () (equal (plist-get seecer--status :state) "violated")))
            (goto-char (point-min))
            (forward-line 11)
            (back-to-indentation)
            (with-current-buffer (seecer-show-counterexample)
              (let ((text (buffer-string)))
                (should (string-match-p "the agent walked into \\(a pit\\|the live Wumpus\\)" text))
                (should (string-match-p (regexp-quote "+----+----+----+----+\n") text))
                (should (string-match-p (regexp-quote "| W") text))))
            (goto-char (point-min))
            (search-forward "(reverse *path*)")
            (replace-match "*path*" t t)
            (search-forward "(face d)")
            (backward-char 2)
            (delete-char 1)
            (insert "(mod (+ d 2) 4)")
            (should (equal (seecer-lsp-test--verdict) "verified"))
            (seecer-lsp-test--wait "the diagnostics to clear" (lambda () (null (seecer-lsp-test--errors))))
            (seecer-lsp-test--wait "seecer/status verified"
                                   (lambda () (equal (plist-get seecer--status :state) "verified")))))
      (when (buffer-live-p buf)
        (with-current-buffer buf
          (set-buffer-modified-p nil)
          (ignore-errors (lsp-workspace-shutdown (car (lsp-workspaces)))))
        (kill-buffer buf))
      (delete-directory dir t))))

;;; seecer-lsp-mode-test.el ends here
