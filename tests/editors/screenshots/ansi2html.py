#!/usr/bin/env python3
"""A terminal screen (tmux capture-pane -e -p) as an HTML page with a terminal look, for
screenshots of the editors' text UIs: ansi2html.py TITLE < screen.txt > screen.html"""
import html, re, sys

BASE = ["#1e1e1e", "#cd3131", "#0dbc79", "#e5e510", "#2472c8", "#bc3fbc", "#11a8cd", "#e5e5e5",
        "#666666", "#f14c4c", "#23d18b", "#f5f543", "#3b8eea", "#d670d6", "#29b8db", "#ffffff"]

def color256(n):
    if n < 16:
        return BASE[n]
    if n < 232:
        n -= 16
        steps = [0, 95, 135, 175, 215, 255]
        return "#%02x%02x%02x" % (steps[n // 36], steps[(n // 6) % 6], steps[n % 6])
    v = 8 + (n - 232) * 10
    return "#%02x%02x%02x" % (v, v, v)

def convert(text):
    out, fg, bg, bold, rev = [], None, None, False, False
    pos = 0
    for m in re.finditer(r"\x1b\[([0-9;]*)m", text):
        out.append((text[pos:m.start()], fg, bg, bold, rev))
        pos = m.end()
        codes = [int(c) if c else 0 for c in m.group(1).split(";")]
        i = 0
        while i < len(codes):
            c = codes[i]
            if c == 0: fg, bg, bold, rev = None, None, False, False
            elif c == 1: bold = True
            elif c == 22: bold = False
            elif c == 7: rev = True
            elif c == 27: rev = False
            elif 30 <= c <= 37: fg = BASE[c - 30]
            elif 90 <= c <= 97: fg = BASE[c - 90 + 8]
            elif 40 <= c <= 47: bg = BASE[c - 40]
            elif 100 <= c <= 107: bg = BASE[c - 100 + 8]
            elif c == 39: fg = None
            elif c == 49: bg = None
            elif c in (38, 48) and i + 2 < len(codes) and codes[i + 1] == 5:
                if c == 38: fg = color256(codes[i + 2])
                else: bg = color256(codes[i + 2])
                i += 2
            elif c in (38, 48) and i + 4 < len(codes) and codes[i + 1] == 2:
                col = "#%02x%02x%02x" % tuple(codes[i + 2:i + 5])
                if c == 38: fg = col
                else: bg = col
                i += 4
            i += 1
    out.append((text[pos:], fg, bg, bold, rev))
    parts = []
    for s, f, b, bo, r in out:
        if not s:
            continue
        if r:
            f, b = (b or "#1e1e1e"), (f or "#d4d4d4")
        style = ";".join(x for x in [f and f"color:{f}", b and f"background:{b}", bo and "font-weight:bold"] if x)
        parts.append(f'<span style="{style}">{html.escape(s)}</span>' if style else html.escape(s))
    return "".join(parts)

title = sys.argv[1] if len(sys.argv) > 1 else "terminal"
body = convert(sys.stdin.read())
print(f"""<!DOCTYPE html><html><head><meta charset="utf-8"><title>{html.escape(title)}</title><style>
body {{ margin: 0; background: #2b2b2b; padding: 18px; }}
.win {{ display: inline-block; border-radius: 8px; overflow: hidden; box-shadow: 0 6px 24px rgba(0,0,0,.5); }}
.bar {{ background: #3c3c3c; color: #bbb; font: 12px sans-serif; padding: 6px 12px; }}
.bar i {{ display: inline-block; width: 11px; height: 11px; border-radius: 50%; margin-right: 6px; vertical-align: -1px; }}
pre {{ margin: 0; padding: 8px 10px; background: #1e1e1e; color: #d4d4d4;
  font: 14px/1.25 'DejaVu Sans Mono', monospace; }}
</style></head><body><div class="win"><div class="bar"><i style="background:#ff5f57"></i><i style="background:#febc2e"></i><i style="background:#28c840"></i> {html.escape(title)}</div><pre>{body}</pre></div></body></html>""")
