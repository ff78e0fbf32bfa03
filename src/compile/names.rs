//! Lisp names → IPVL identifiers. IPVL names are `[A-Za-z_][A-Za-z0-9_]*`; Lisp names have
//! `-`, `*`, `?` and more. Mangling is readable (`has-arrow` → `has_arrow`) and the caller
//! makes names unique where two Lisp names meet.

/// IPVL's reserved words: a mangled name equal to one gets a trailing `_`.
const RESERVED: &[&str] = &[
    "defun", "end", "let", "unlet", "sym", "if", "goto", "assume", "assert", "return", "div", "mod", "and", "or",
    "not", "true", "false",
];

/// A readable IPVL identifier for a Lisp symbol name (upper-case, as read).
pub fn mangle(lisp: &str) -> String {
    let lower = lisp.to_lowercase();
    let mut out = String::new();
    for c in lower.chars() {
        match c {
            'a'..='z' | '0'..='9' => out.push(c),
            '-' | '_' | ':' | '.' => out.push('_'),
            '*' => out.push_str("_s_"),
            '+' => out.push_str("_plus_"),
            '?' => out.push_str("q_"),
            '/' => out.push_str("_sl_"),
            '=' => out.push_str("_eq_"),
            '<' => out.push_str("_lt_"),
            '>' => out.push_str("_gt_"),
            '!' => out.push_str("_bang_"),
            '%' => out.push_str("_pct_"),
            '&' => out.push_str("_amp_"),
            '$' => out.push_str("_dollar_"),
            c => out.push_str(&format!("_u{:x}_", c as u32)),
        }
    }
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert_str(0, "v_");
    }
    if RESERVED.contains(&out.as_str()) {
        out.push('_');
    }
    out
}

/// The IPVL name of a global (special) variable: `*world-size*` → `g_world_size`.
pub fn global(lisp: &str) -> String {
    let core = lisp.strip_prefix('*').and_then(|s| s.strip_suffix('*')).filter(|s| !s.is_empty()).unwrap_or(lisp);
    format!("g_{}", mangle(core).trim_matches('_'))
}

/// The IPVL name of a user function; built-in names are avoided with an `f_` prefix.
pub fn function(lisp: &str) -> String {
    let m = mangle(lisp);
    if crate::ipvl::builtins::BUILTINS.contains(&m.as_str()) || m.starts_with("g_") || m.starts_with('_') {
        format!("f_{m}")
    } else {
        m
    }
}

/// The IPVL name of a lexical variable before uniquing: never `g_…` or `_…` (those are
/// globals and compiler temporaries).
pub fn local(lisp: &str) -> String {
    let m = mangle(lisp);
    if m.starts_with("g_") || m.starts_with('_') {
        format!("l_{m}")
    } else {
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn mangling() {
        assert_eq!(mangle("HAS-ARROW"), "has_arrow");
        assert_eq!(global("*WORLD-SIZE*"), "g_world_size");
        assert_eq!(mangle("?TARGET-POSE"), "q_target_pose");
        assert_eq!(mangle("1+"), "v_1_plus_");
        assert_eq!(mangle("IF"), "if_");
        assert_eq!(function("LIST"), "f_list");
        assert_eq!(local("G-X"), "l_g_x");
    }
}
