//! Option lists of on/off switches (`--solver-layers`, `--fast-paths`): `all`, `none`, or a
//! comma-separated list of names, each optionally prefixed with `-` to turn it off
//! (`all,-cores`); items apply left to right, from `none`.

/// Parses `s` into a `T` given its all-on and all-off values and the switch of each name;
/// `what` and `names` word the error for an unknown name.
pub fn parse<T: Clone>(
    s: &str,
    all: T,
    none: T,
    flag: for<'a> fn(&'a mut T, &str) -> Option<&'a mut bool>,
    what: &str,
    names: &[&str],
) -> Result<T, String> {
    let mut v = none.clone();
    for item in s.split(',').map(str::trim).filter(|i| !i.is_empty()) {
        match item {
            "all" => v = all.clone(),
            "none" => v = none.clone(),
            _ => {
                let (on, name) = match item.strip_prefix('-') {
                    Some(n) => (false, n),
                    None => (true, item),
                };
                match flag(&mut v, name) {
                    Some(x) => *x = on,
                    None => return Err(format!("unknown {what} `{name}` (known: all, none, {})", names.join(", "))),
                }
            }
        }
    }
    Ok(v)
}
