//! A concrete reference interpreter for IPVL, written independently of the symbolic engine:
//! it runs a program on one assignment of its `sym`s with exact integers and rationals. Tests
//! enumerate every assignment and compare with what the engine reports.
#![allow(dead_code)]

use num::{BigInt, BigRational, Integer, Zero};
use seecer::ipvl::{BinOp, Expr, FloatFormat, FuncId, InstrKind, Name, Operand, Program, SymType, UnOp};
use std::collections::HashMap;

#[derive(Clone, Debug, PartialEq)]
pub enum CVal {
    Int(BigInt),
    Real(BigRational),
    /// A float: its exact value and format (`1.5f0`, `2d0`).
    Float(BigRational, FloatFormat),
    Bool(bool),
    Str(String),
}

impl CVal {
    fn type_ok_num(&self) -> bool {
        matches!(self, CVal::Int(_) | CVal::Real(_) | CVal::Float(..))
    }
    fn format(&self) -> Option<FloatFormat> {
        match self {
            CVal::Float(_, f) => Some(*f),
            _ => None,
        }
    }
    fn real(&self) -> BigRational {
        match self {
            CVal::Int(i) => BigRational::from_integer(i.clone()),
            CVal::Real(r) | CVal::Float(r, _) => r.clone(),
            _ => BigRational::zero(),
        }
    }
}

/// How a concrete run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    Finished,
    /// An `assume` was false.
    Pruned,
    /// A violation: kind (as in the JSON schema) and 1-based line.
    Violation(String, u32),
    /// Ran past the step limit.
    OutOfSteps,
}

type Env = HashMap<Name, Vec<CVal>>;

struct Frame {
    func: Option<FuncId>,
    call_ip: usize,
    env: Env,
}

pub fn run(prog: &Program, inputs: &HashMap<String, CVal>, max_steps: u64) -> Outcome {
    let mut globals: Env = HashMap::new();
    let mut env: Env = HashMap::new();
    let mut func: Option<FuncId> = None;
    let mut ip = 0usize;
    let mut frames: Vec<Frame> = Vec::new();
    let mut sym_counts: HashMap<String, u32> = HashMap::new();
    let mut steps = 0u64;

    macro_rules! viol {
        ($kind:expr) => {
            return Outcome::Violation($kind.to_string(), prog.body(func)[ip].loc.line)
        };
    }

    loop {
        steps += 1;
        if steps > max_steps {
            return Outcome::OutOfSteps;
        }
        let body = prog.body(func);
        // Value to return to the caller, if this step returns.
        let mut ret: Option<CVal> = None;
        if ip >= body.len() {
            if func.is_none() {
                return Outcome::Finished;
            }
            ret = Some(CVal::Bool(false));
        } else {
            let instr = &body[ip];
            let lookup = |n: Name, env: &Env, globals: &Env, func: Option<FuncId>| -> Option<CVal> {
                if func.is_some() {
                    if let Some(v) = env.get(&n).and_then(|s| s.last()) {
                        return Some(v.clone());
                    }
                }
                globals.get(&n).and_then(|s| s.last()).cloned()
            };
            macro_rules! operand {
                ($o:expr) => {
                    match $o {
                        Operand::Var(n) => match lookup(*n, &env, &globals, func) {
                            Some(v) => v,
                            None => viol!("undefined-variable"),
                        },
                        Operand::Int(i) => CVal::Int(i.clone()),
                        Operand::Real(r) => CVal::Real(r.clone()),
                        Operand::Float(r, f) => CVal::Float(r.clone(), *f),
                        Operand::Bool(b) => CVal::Bool(*b),
                        Operand::Str(s) => CVal::Str(s.to_string()),
                    }
                };
            }
            macro_rules! cond {
                ($o:expr) => {
                    match operand!($o) {
                        CVal::Bool(b) => b,
                        _ => viol!("type-error"),
                    }
                };
            }
            let assign = |n: Name, v: CVal, is_let: bool, env: &mut Env, globals: &mut Env, func: Option<FuncId>| {
                let in_frame = func.is_some() && env.get(&n).is_some_and(|s| !s.is_empty());
                let target: &mut Env = if func.is_none() {
                    globals
                } else if is_let || in_frame {
                    env
                } else if globals.get(&n).is_some_and(|s| !s.is_empty()) {
                    globals
                } else {
                    env
                };
                let stack = target.entry(n).or_default();
                if is_let || stack.is_empty() {
                    stack.push(v);
                } else {
                    *stack.last_mut().unwrap() = v;
                }
            };
            // A call (whether its result is assigned or dropped) enters the callee's frame.
            if let InstrKind::Call(c) | InstrKind::Assign { expr: Expr::Call(c), .. } = &instr.kind {
                let mut args = Vec::new();
                for a in &c.args {
                    args.push(operand!(a));
                }
                let Some(f) = c.target else { viol!("unknown-function") };
                let fd = &prog.functions[f];
                if fd.params.len() != args.len() {
                    viol!("arity");
                }
                let mut new_env: Env = HashMap::new();
                for (p, a) in fd.params.iter().zip(args) {
                    new_env.entry(*p).or_default().push(a);
                }
                frames.push(Frame { func, call_ip: ip, env: std::mem::replace(&mut env, new_env) });
                func = Some(f);
                ip = 0;
                continue;
            }
            match &instr.kind {
                InstrKind::Label(_) => {}
                InstrKind::Assign { dst, expr, is_let } => {
                    let v = match expr {
                        Expr::Operand(o) => operand!(o),
                        Expr::Unary(UnOp::Not, o) => match operand!(o) {
                            CVal::Bool(b) => CVal::Bool(!b),
                            _ => viol!("type-error"),
                        },
                        Expr::Unary(UnOp::Neg, o) => match operand!(o) {
                            CVal::Int(i) => CVal::Int(-i),
                            CVal::Real(r) => CVal::Real(-r),
                            // seecer has no -0.0 (SBCL's `(- 0.0)`).
                            CVal::Float(r, _) if r.is_zero() => viol!("unsupported"),
                            CVal::Float(r, f) => CVal::Float(-r, f),
                            _ => viol!("type-error"),
                        },
                        Expr::Binary(op, a, b) => {
                            let a = operand!(a);
                            let b = operand!(b);
                            match binary(*op, &a, &b) {
                                Ok(v) => v,
                                Err(k) => viol!(k),
                            }
                        }
                        // Calls are entered before this match.
                        Expr::Call(_) => unreachable!(),
                    };
                    assign(*dst, v, *is_let, &mut env, &mut globals, func);
                }
                InstrKind::Call(_) => unreachable!(),
                InstrKind::Unlet(n) => {
                    let in_frame = func.is_some() && env.get(n).is_some_and(|s| !s.is_empty());
                    let target = if in_frame { &mut env } else { &mut globals };
                    match target.get_mut(n) {
                        Some(s) if !s.is_empty() => {
                            s.pop();
                        }
                        _ => viol!("undefined-variable"),
                    }
                }
                InstrKind::Sym(n, t, display) => {
                    let base = match display {
                        Some(Operand::Str(s)) => s.to_string(),
                        _ => prog.name(*n).to_string(),
                    };
                    let c = sym_counts.entry(base.clone()).or_insert(0);
                    *c += 1;
                    let key = if *c == 1 { base } else { format!("{base}#{c}") };
                    let v = inputs.get(&key).cloned().unwrap_or(match t {
                        SymType::Int => CVal::Int(BigInt::zero()),
                        SymType::Real => CVal::Real(BigRational::zero()),
                        SymType::Bool => CVal::Bool(false),
                        SymType::Str => CVal::Str(String::new()),
                    });
                    assign(*n, v, false, &mut env, &mut globals, func);
                }
                InstrKind::If { cond, target, .. } => {
                    if cond!(cond) {
                        ip = *target;
                        continue;
                    }
                }
                InstrKind::Goto { target, .. } => {
                    ip = *target;
                    continue;
                }
                InstrKind::Assume(o) => {
                    if !cond!(o) {
                        return Outcome::Pruned;
                    }
                }
                InstrKind::Assert(o, _) => {
                    if !cond!(o) {
                        viol!("assert");
                    }
                }
                InstrKind::Return(o) => {
                    let v = operand!(o);
                    if func.is_none() {
                        return Outcome::Finished;
                    }
                    ret = Some(v);
                }
            }
        }
        if let Some(v) = ret {
            let fr = frames.pop().expect("return inside a function has a caller");
            func = fr.func;
            env = fr.env;
            ip = fr.call_ip;
            if let InstrKind::Assign { dst, is_let, .. } = &prog.body(func)[ip].kind {
                let (d, l) = (*dst, *is_let);
                let in_frame = func.is_some() && env.get(&d).is_some_and(|s| !s.is_empty());
                let target: &mut Env = if func.is_none() {
                    &mut globals
                } else if l || in_frame {
                    &mut env
                } else if globals.get(&d).is_some_and(|s| !s.is_empty()) {
                    &mut globals
                } else {
                    &mut env
                };
                let stack = target.entry(d).or_default();
                if l || stack.is_empty() {
                    stack.push(v);
                } else {
                    *stack.last_mut().unwrap() = v;
                }
            }
        }
        ip += 1;
    }
}

/// The nearest `f64` to `r`, independently of seecer's rounding: `r`'s decimal expansion
/// (exact for a dyadic rational, else cut after 1200 digits with a sticky `1` after them, so
/// no tie is made or lost) parsed by Rust's correctly rounded parser.
pub fn nearest_f64(r: &BigRational) -> f64 {
    decimal(r).parse().unwrap_or(f64::NAN)
}

/// As [`nearest_f64`] for `f32` (parsed directly: no double rounding).
pub fn nearest_f32(r: &BigRational) -> f32 {
    decimal(r).parse().unwrap_or(f32::NAN)
}

fn decimal(r: &BigRational) -> String {
    use num::Signed;
    let mut out = if r.is_negative() { "-".to_string() } else { String::new() };
    let a = r.abs();
    let (int, mut rem) = a.numer().div_rem(a.denom());
    out.push_str(&int.to_string());
    out.push('.');
    let ten = BigInt::from(10);
    for _ in 0..1200 {
        if rem.is_zero() {
            break;
        }
        rem *= &ten;
        let (d, r2) = rem.div_rem(a.denom());
        out.push_str(&d.to_string());
        rem = r2;
    }
    if !rem.is_zero() {
        out.push('1');
    }
    out.push('0');
    out
}

/// A float operation as the hardware computes it (each operand first converted to the wider
/// format, as SBCL does): an infinity is SBCL's `floating-point-overflow` (`error`), a
/// negative zero seecer's `unsupported`.
fn hardware(op: BinOp, a: &CVal, b: &CVal, f: FloatFormat) -> Result<CVal, &'static str> {
    let (x, y) = (a.real(), b.real());
    let r = match f {
        FloatFormat::Double => {
            let (x, y) = (nearest_f64(&x), nearest_f64(&y));
            match op {
                BinOp::Add => x + y,
                BinOp::Sub => x - y,
                BinOp::Mul => x * y,
                _ => x / y,
            }
        }
        FloatFormat::Single => {
            let (x, y) = (nearest_f32(&x), nearest_f32(&y));
            f64::from(match op {
                BinOp::Add => x + y,
                BinOp::Sub => x - y,
                BinOp::Mul => x * y,
                _ => x / y,
            })
        }
    };
    if !r.is_finite() {
        return Err("error");
    }
    if r == 0.0 && r.is_sign_negative() {
        return Err("unsupported");
    }
    Ok(CVal::Float(BigRational::from_float(r).unwrap_or_default(), f))
}

/// `op` with float contagion: a float operand makes the result a float of the wider format,
/// computed in that format's binary arithmetic.
fn binary(op: BinOp, a: &CVal, b: &CVal) -> Result<CVal, &'static str> {
    let r = exact(op, a, b)?;
    let f = match (a.format(), b.format()) {
        (Some(FloatFormat::Double), _) | (_, Some(FloatFormat::Double)) => FloatFormat::Double,
        (Some(_), _) | (_, Some(_)) => FloatFormat::Single,
        (None, None) => return Ok(r),
    };
    if matches!(op, BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div) {
        return hardware(op, a, b, f);
    }
    if matches!(op, BinOp::Mod | BinOp::IntDiv) {
        return floor_division(op, a, b, f, &r);
    }
    Ok(r)
}

/// `div` (`floor`'s quotient) and `mod` with a float operand as SBCL computes them, in the
/// hardware's arithmetic of format `f` (review7 3: this oracle took the exact values, as the
/// engine did, so it could not see review7 1): `truncate` the rounded quotient `x/y` to `t`,
/// the remainder `x - t·y` (each operation rounded), then `floor`'s adjustment (`t - 1`,
/// remainder `+ y`) when the remainder is nonzero and `x` of the other sign than `y` (SBCL's
/// `floor` and `mod` in `code/numbers.lisp`). seecer models
/// only the exact values (`exact`, computed by [`exact`]): where SBCL's differ the engine must
/// say `unsupported`, as for a `-0.0` remainder.
fn floor_division(op: BinOp, a: &CVal, b: &CVal, f: FloatFormat, exact: &CVal) -> Result<CVal, &'static str> {
    let (x, y) = (a.real(), b.real());
    let (q, rem) = match f {
        FloatFormat::Double => {
            let (x, y) = (nearest_f64(&x), nearest_f64(&y));
            let t = (x / y).trunc();
            let rem = x - t * y;
            if rem != 0.0 && if y < 0.0 { x > 0.0 } else { x < 0.0 } {
                (t - 1.0, rem + y)
            } else {
                (t, rem)
            }
        }
        FloatFormat::Single => {
            let (x, y) = (nearest_f32(&x), nearest_f32(&y));
            let t = (x / y).trunc();
            let rem = x - t * y;
            let (q, rem) =
                if rem != 0.0 && if y < 0.0 { x > 0.0 } else { x < 0.0 } { (t - 1.0, rem + y) } else { (t, rem) };
            (f64::from(q), f64::from(rem))
        }
    };
    if !q.is_finite() || !rem.is_finite() {
        return Err("error");
    }
    if rem == 0.0 && rem.is_sign_negative() {
        return Err("unsupported");
    }
    // seecer's `floor` computes its second value from the quotient, so it models `div` and
    // `mod` where both of SBCL's values are exact (`float_ops::floor_exact`).
    let (x, y) = (nearest(&x, f), nearest(&y, f));
    let exact_q = (&x / &y).floor();
    let exact_rem = &x - &exact_q * &y;
    let (q, rem) = (BigRational::from_float(q).unwrap_or_default(), BigRational::from_float(rem).unwrap_or_default());
    if q != exact_q || rem != exact_rem {
        return Err("unsupported");
    }
    let want = match exact {
        CVal::Int(i) => BigRational::from_integer(i.clone()),
        CVal::Real(r) => r.clone(),
        _ => return Err("type-error"),
    };
    let got = if op == BinOp::Mod { rem } else { q };
    if got != want {
        return Err("unsupported");
    }
    Ok(if op == BinOp::Mod { CVal::Float(got, f) } else { CVal::Int(got.to_integer()) })
}

/// `r` rounded to format `f` by the hardware's conversion.
fn nearest(r: &BigRational, f: FloatFormat) -> BigRational {
    match f {
        FloatFormat::Double => BigRational::from_float(nearest_f64(r)),
        FloatFormat::Single => BigRational::from_float(nearest_f32(r)),
    }
    .unwrap_or_default()
}

fn exact(op: BinOp, a: &CVal, b: &CVal) -> Result<CVal, &'static str> {
    use CVal::*;
    let num = a.type_ok_num() && b.type_ok_num();
    let both_int = matches!((a, b), (Int(_), Int(_)));
    Ok(match op {
        BinOp::Eq | BinOp::Ne => {
            let same = if num { a.real() == b.real() } else { a == b };
            Bool(if op == BinOp::Eq { same } else { !same })
        }
        // A float never equals a rational or a float of the other format.
        BinOp::Eql => Bool(if num { a.format() == b.format() && a.real() == b.real() } else { a == b }),
        BinOp::And | BinOp::Or => match (a, b) {
            (Bool(x), Bool(y)) => Bool(if op == BinOp::And { *x && *y } else { *x || *y }),
            _ => return Err("type-error"),
        },
        _ if !num => return Err("type-error"),
        BinOp::Add | BinOp::Sub | BinOp::Mul => {
            if both_int {
                let (Int(x), Int(y)) = (a, b) else { unreachable!() };
                Int(match op {
                    BinOp::Add => x + y,
                    BinOp::Sub => x - y,
                    _ => x * y,
                })
            } else {
                let (x, y) = (a.real(), b.real());
                Real(match op {
                    BinOp::Add => x + y,
                    BinOp::Sub => x - y,
                    _ => x * y,
                })
            }
        }
        BinOp::Lt => Bool(a.real() < b.real()),
        BinOp::Le => Bool(a.real() <= b.real()),
        BinOp::Gt => Bool(a.real() > b.real()),
        BinOp::Ge => Bool(a.real() >= b.real()),
        BinOp::Div | BinOp::IntDiv | BinOp::Mod => {
            if b.real().is_zero() {
                return Err("division-by-zero");
            }
            match op {
                BinOp::Div => Real(a.real() / b.real()),
                BinOp::IntDiv if both_int => {
                    let (Int(x), Int(y)) = (a, b) else { unreachable!() };
                    Int(x.div_floor(y))
                }
                BinOp::IntDiv => Int((a.real() / b.real()).floor().to_integer()),
                _ if both_int => {
                    let (Int(x), Int(y)) = (a, b) else { unreachable!() };
                    Int(x.mod_floor(y))
                }
                _ => {
                    let q = BigRational::from_integer((a.real() / b.real()).floor().to_integer());
                    Real(a.real() - b.real() * q)
                }
            }
        }
    })
}
