//! [`Program`] → IPVL text that [`super::parse`] reads back to the same program.

use super::*;
use num::{BigInt, Integer, One, Signed, ToPrimitive, Zero};
use std::fmt::Write;

/// Prints `prog` as IPVL. With `locs`, every instruction gets a `# file:line:col` comment
/// naming the source it came from, and the program starts with a `# source NAME = NAME`
/// comment for each name that stands for a source name.
pub fn print(prog: &Program, locs: bool) -> String {
    let mut out = String::new();
    if locs {
        // By name, so that the text does not depend on the order names were interned in.
        let mut sources: Vec<(&str, &str)> =
            prog.source_names.iter().map(|(n, s)| (prog.name(*n), &**s)).filter(|(_, s)| !s.contains('\n')).collect();
        sources.sort();
        for (n, s) in sources {
            let _ = writeln!(out, "# source {n} = {s}");
        }
    }
    for f in &prog.functions {
        let params: Vec<&str> = f.params.iter().map(|p| prog.name(*p)).collect();
        line(&mut out, prog, locs, f.loc, &format!("defun {}({})", prog.name(f.name), params.join(", ")));
        body(&mut out, prog, locs, &f.body, "  ");
        out.push_str("end defun;\n");
    }
    body(&mut out, prog, locs, &prog.top, "");
    out
}

/// The instructions of one body. A jump whose target is not its label (the optimiser,
/// `opt.rs`, drops a label whose next instruction has its span and points the jumps at that
/// instruction) gets its label printed before the target, so the text parses back.
fn body(out: &mut String, prog: &Program, locs: bool, body: &[Instr], indent: &str) {
    let mut implicit: std::collections::BTreeMap<usize, Vec<Name>> = Default::default();
    for i in body {
        if let InstrKind::If { label, target, .. } | InstrKind::Goto { label, target } = &i.kind {
            let at_label = matches!(body.get(*target).map(|t| &t.kind), Some(InstrKind::Label(l)) if l == label);
            let names = implicit.entry(*target).or_default();
            if !at_label && !names.contains(label) {
                names.push(*label);
            }
        }
    }
    for (k, i) in body.iter().enumerate() {
        for l in implicit.get(&k).into_iter().flatten() {
            line(out, prog, locs, i.loc, &format!("{}:", prog.name(*l)));
        }
        instr(out, prog, locs, i, indent);
    }
}

fn line(out: &mut String, prog: &Program, locs: bool, loc: Loc, text: &str) {
    out.push_str(text);
    if locs {
        let _ = write!(out, "    # {}:{}:{}", prog.file(loc), loc.line, loc.col);
    }
    out.push('\n');
}

fn instr(out: &mut String, prog: &Program, locs: bool, i: &Instr, indent: &str) {
    let n = |x: Name| prog.name(x).to_string();
    let text = match &i.kind {
        InstrKind::Label(l) => format!("{}:", n(*l)),
        InstrKind::Assign { dst, expr: e, is_let } => {
            format!("{indent}{}{} := {};", if *is_let { "let " } else { "" }, n(*dst), expr(prog, e))
        }
        InstrKind::Unlet(x) => format!("{indent}unlet {};", n(*x)),
        InstrKind::Sym(x, t, None) => format!("{indent}sym {} {};", n(*x), t.text()),
        InstrKind::Sym(x, t, Some(o)) => format!("{indent}sym {} {} {};", n(*x), t.text(), operand(prog, o)),
        InstrKind::If { cond, label, .. } => {
            format!("{indent}if {} goto {};", operand(prog, cond), n(*label))
        }
        InstrKind::Goto { label, .. } => format!("{indent}goto {};", n(*label)),
        InstrKind::Assume(c) => format!("{indent}assume {};", operand(prog, c)),
        InstrKind::Assert(c, None) => format!("{indent}assert {};", operand(prog, c)),
        InstrKind::Assert(c, Some(m)) => {
            format!("{indent}assert {} {};", operand(prog, c), string(m))
        }
        InstrKind::Return(c) => format!("{indent}return {};", operand(prog, c)),
        InstrKind::Call(c) => format!("{indent}{};", call(prog, c)),
    };
    line(out, prog, locs, i.loc, &text);
}

fn expr(prog: &Program, e: &Expr) -> String {
    match e {
        Expr::Operand(o) => operand(prog, o),
        Expr::Binary(op, a, b) => {
            format!("{} {} {}", operand(prog, a), op.text(), operand(prog, b))
        }
        Expr::Unary(UnOp::Not, a) => format!("not {}", operand(prog, a)),
        Expr::Unary(UnOp::Neg, a) => format!("- {}", operand(prog, a)),
        Expr::Call(c) => call(prog, c),
    }
}

fn call(prog: &Program, c: &Call) -> String {
    let args: Vec<String> = c.args.iter().map(|a| operand(prog, a)).collect();
    format!("{}({})", prog.name(c.func), args.join(", "))
}

pub(crate) fn operand(prog: &Program, o: &Operand) -> String {
    match o {
        Operand::Var(v) => prog.name(*v).to_string(),
        Operand::Int(i) => i.to_string(),
        Operand::Real(r) => decimal(r),
        Operand::Float(r, f) => format!("{}{}0", decimal(r), f.marker()),
        Operand::Bool(b) => b.to_string(),
        Operand::Str(s) => string(s),
    }
}

fn string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Exact decimal text of a rational whose denominator has only the factors 2 and 5 (every
/// literal the compiler emits: `real_operand` divides the others out), so that printed IPVL
/// reads back as the same program and two programs that differ only in a literal never print
/// (or fingerprint) alike. A denominator 2^a·5^b needs max(a, b) places. Any other rational
/// would need infinitely many; it is printed to 40 places (never emitted as a literal).
fn decimal(r: &num::BigRational) -> String {
    let neg = r.is_negative();
    let r = r.abs();
    let (int, mut rem) = r.numer().div_rem(r.denom());
    let mut s = format!("{}{}.", if neg { "-" } else { "" }, int);
    if rem.is_zero() {
        s.push('0');
        return s;
    }
    let places = decimal_places(r.denom()).unwrap_or(40);
    let ten = BigInt::from(10);
    for _ in 0..places {
        if rem.is_zero() {
            break;
        }
        rem *= &ten;
        let (d, r2) = rem.div_rem(r.denom());
        s.push_str(&d.to_u8().unwrap_or(0).to_string());
        rem = r2;
    }
    s
}

/// max(a, b) for a denominator 2^a·5^b, or `None` when it has another prime factor. The loops
/// are bounded by the denominator's bit length.
fn decimal_places(d: &BigInt) -> Option<usize> {
    let (two, five) = (BigInt::from(2), BigInt::from(5));
    let mut d = d.clone();
    let (mut a, mut b) = (0usize, 0usize);
    while !d.is_zero() && (&d % &two).is_zero() {
        d /= &two;
        a += 1;
    }
    while !d.is_zero() && (&d % &five).is_zero() {
        d /= &five;
        b += 1;
    }
    d.is_one().then_some(a.max(b))
}
