//! Lisp names → IPVL identifiers. IPVL names are `[A-Za-z_][A-Za-z0-9_]*`; Lisp names have
//! `-`, `*`, `?` and more. Mangling is readable for the usual names (`has-arrow` →
//! `has_arrow`, `*world-size*` → `g_world_size`) and *injective*: two different Lisp names
//! never get one IPVL name, or `*pose*` and `pose`, `foo-bar` and `foo_bar`, `|a|` and `a`
//! would be one variable. The compiler caches fragments per top-level form, so the names must
//! be a pure function of the Lisp name (no registry that depends on the order of forms).
//!
//! How: Lisp names are upper case as read, and their letters become lower case; so upper-case
//! IPVL letters are free for markers. Every other character is an escape `X…X` with an
//! upper-case payload (`*` → `XSX`, `_` → `XUSX`, a lower-case `a` → `XU61X`), a name that
//! is empty or starts with a digit gets the prefix `N`, an IPVL reserved word the suffix `R`,
//! and the kinds of names get prefixes of their own (`g_`, `G_`, `F_`, `L_`).

/// IPVL's reserved words: a mangled name equal to one gets the suffix `R`.
const RESERVED: &[&str] = &[
    "defun", "end", "let", "unlet", "sym", "if", "goto", "assume", "assert", "return", "div", "mod", "and", "or",
    "not", "true", "false",
];

/// A readable IPVL identifier for a Lisp symbol name (upper-case, as read); different names
/// give different identifiers.
pub fn mangle(lisp: &str) -> String {
    let mut out = String::new();
    for c in lisp.chars() {
        let esc = match c {
            'A'..='Z' => {
                out.push(c.to_ascii_lowercase());
                continue;
            }
            '0'..='9' => {
                out.push(c);
                continue;
            }
            '-' => {
                out.push('_');
                continue;
            }
            '*' => "S".to_string(),
            '+' => "P".to_string(),
            '?' => "Q".to_string(),
            '/' => "SL".to_string(),
            '=' => "EQ".to_string(),
            '<' => "LT".to_string(),
            '>' => "GT".to_string(),
            '!' => "B".to_string(),
            '%' => "PCT".to_string(),
            '&' => "AMP".to_string(),
            '$' => "D".to_string(),
            '_' => "US".to_string(),
            '.' => "DOT".to_string(),
            c => format!("U{:X}", c as u32),
        };
        out.push('X');
        out.push_str(&esc);
        out.push('X');
    }
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, 'N');
    }
    if RESERVED.contains(&out.as_str()) {
        out.push('R');
    }
    out
}

/// The IPVL name of a global (special) variable: `*world-size*` → `g_world_size`; a global
/// without earmuffs, `world-size` → `G_world_size`.
pub fn global(lisp: &str) -> String {
    match lisp.strip_prefix('*').and_then(|s| s.strip_suffix('*')).filter(|s| !s.is_empty()) {
        Some(core) => format!("g_{}", mangle(core)),
        None => format!("G_{}", mangle(lisp)),
    }
}

/// The IPVL name of a user function; built-in names and names a prefix of the compiler's
/// could be taken for are avoided with an `F_` prefix.
pub fn function(lisp: &str) -> String {
    let m = mangle(lisp);
    if crate::ipvl::builtins::BUILTINS.contains(&m.as_str()) || m.starts_with("g_") || m.starts_with('_') {
        format!("F_{m}")
    } else {
        m
    }
}

/// The IPVL name of a local function lifted out of `outer` (the `counter`-th): `_L_` cannot
/// occur in a mangled name, so it is no user function's.
pub fn lifted(outer: &str, lisp: &str, counter: usize) -> String {
    format!("{outer}_L_{}_{counter}", mangle(lisp))
}

/// The IPVL name of a lexical variable before uniquing: never `g_…` or `_…` (those are
/// globals and compiler temporaries).
pub fn local(lisp: &str) -> String {
    let m = mangle(lisp);
    if m.starts_with("g_") || m.starts_with('_') {
        format!("L_{m}")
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
        assert_eq!(global("WORLD-SIZE"), "G_world_size");
        assert_eq!(mangle("?TARGET-POSE"), "XQXtarget_pose");
        assert_eq!(mangle("1+"), "N1XPX");
        assert_eq!(mangle("IF"), "ifR");
        assert_eq!(function("LIST"), "F_list");
        assert_eq!(local("G-X"), "L_g_x");
        assert_eq!(lifted("f0", "H5", 3), "f0_L_h5_3");
    }

    /// Different Lisp names never share an IPVL name, within a kind or across kinds: every
    /// pair of names from an alphabet of the characters that could collide.
    #[test]
    fn mangling_is_injective() {
        let alphabet = ['A', 'a', 'X', 'x', 'G', 'S', 's', '-', '_', '*', '.', '1', '+', 'Q', '?', 'R', 'ä', 'Ä', 'N'];
        let mut names = vec![String::new()];
        let mut frontier = vec![String::new()];
        for _ in 0..3 {
            let mut next = Vec::new();
            for n in &frontier {
                for c in alphabet {
                    next.push(format!("{n}{c}"));
                }
            }
            names.extend(next.iter().cloned());
            frontier = next;
        }
        names.extend(["IF", "IFR", "DEFUN", "G-X", "F-LIST", "LIST", "*X*", "X", "**", "***"].map(String::from));
        let mut seen: std::collections::HashMap<String, (String, &str)> = std::collections::HashMap::new();
        for n in &names {
            let kinds = [("mangle", mangle(n)), ("global", global(n)), ("function", function(n)), ("local", local(n))];
            for (kind, m) in kinds {
                assert!(
                    m.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                        && m.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'),
                    "{kind} {n:?} → {m:?} is no IPVL identifier"
                );
                if kind == "mangle" {
                    // The bare mangling is only an ingredient; its injectivity shows in the others.
                    continue;
                }
                if let Some((other, k)) = seen.insert(m.clone(), (n.clone(), kind)) {
                    // A global and a function may share a name (IPVL keeps them apart), and
                    // locals are uniqued per binding, but one kind must never merge two names.
                    assert!(other == *n || k != kind, "{kind}: {other:?} and {n:?} both → {m:?}");
                    assert!(
                        !(kind == "global" || k == "global") || other == *n,
                        "{k} {other:?} and {kind} {n:?} both → {m:?}"
                    );
                }
            }
        }
    }
}
