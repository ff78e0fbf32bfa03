//! A random generator of small IPVL programs for differential testing: bounded integer syms,
//! arithmetic including div/mod/`/`, branches, bounded loops (some with symbolic bounds),
//! calls, let/unlet shadowing, assertions, and now and then a deliberate error.
#![allow(dead_code)]

pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next(&mut self) -> u64 {
        // xorshift64*
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n.max(1)
    }
    pub fn range(&mut self, lo: i64, hi: i64) -> i64 {
        lo + self.below((hi - lo + 1) as u64) as i64
    }
    pub fn chance(&mut self, percent: u64) -> bool {
        self.below(100) < percent
    }
    pub fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len() as u64) as usize]
    }
}

/// A generated program and the bounds of its integer syms (name, low, high).
pub struct Generated {
    pub text: String,
    pub syms: Vec<(String, i64, i64)>,
    pub bool_syms: Vec<String>,
}

struct G<'r> {
    rng: &'r mut Rng,
    out: String,
    ints: Vec<String>,
    bools: Vec<String>,
    fresh: usize,
    funcs: Vec<(String, usize)>,
    depth: usize,
    loops: usize,
    /// Loop counters: never assigned by other statements, so every loop ends.
    counters: Vec<String>,
}

impl G<'_> {
    fn name(&mut self, p: &str) -> String {
        self.fresh += 1;
        format!("{p}{}", self.fresh)
    }
    fn int_operand(&mut self) -> String {
        if self.ints.is_empty() || self.rng.chance(20) {
            self.rng.range(-3, 3).to_string()
        } else {
            self.rng.pick(&self.ints).clone()
        }
    }
    fn bool_operand(&mut self) -> String {
        if self.bools.is_empty() || self.rng.chance(10) {
            if self.rng.chance(50) {
                "true".into()
            } else {
                "false".into()
            }
        } else {
            self.rng.pick(&self.bools).clone()
        }
    }
    fn line(&mut self, s: &str) {
        self.out.push_str(s);
        self.out.push('\n');
    }
    /// A fresh Boolean variable holding a comparison of integer operands.
    fn fresh_cond(&mut self) -> String {
        let c = self.name("c");
        let op = *self.rng.pick(&["<", "<=", ">", ">=", "=", "!="]);
        let (a, b) = (self.int_operand(), self.int_operand());
        self.line(&format!("{c} := {a} {op} {b};"));
        c
    }
    fn stmt(&mut self) {
        let k = self.rng.below(100);
        match k {
            0..=19 => {
                let v = self.target_int();
                let op = *self.rng.pick(&["+", "-", "*", "div", "mod", "+", "-"]);
                let a = self.int_operand();
                // Divisors are mostly non-zero literals, sometimes variables that may be zero.
                let b = if (op == "div" || op == "mod") && self.rng.chance(85) {
                    self.rng.pick(&["2", "3", "-2", "-3", "5"]).to_string()
                } else {
                    self.int_operand()
                };
                self.line(&format!("{v} := {a} {op} {b};"));
                self.ints.push(v);
            }
            20..=29 => {
                let c = self.fresh_cond();
                if self.rng.chance(40) && !self.bools.is_empty() {
                    let d = self.name("c");
                    let op = *self.rng.pick(&["and", "or"]);
                    let other = self.bool_operand();
                    self.line(&format!("{d} := {c} {op} {other};"));
                    self.bools.push(d);
                } else if self.rng.chance(20) {
                    let d = self.name("c");
                    self.line(&format!("{d} := not {c};"));
                    self.bools.push(d);
                }
                self.bools.push(c);
            }
            30..=34 => {
                // Real division and a comparison on the real result.
                let r = self.name("r");
                let a = self.int_operand();
                let b = if self.rng.chance(70) {
                    self.rng.pick(&["2", "-3", "4", "2f0", "-0.5d0"]).to_string()
                } else {
                    self.int_operand()
                };
                if self.rng.chance(40) {
                    // Float arithmetic on an integer: exact in binary (products by powers of
                    // two, integer sums), so seecer computes it also for symbolic integers;
                    // `* -0.5d0` of 0 is -0.0, which seecer reports as unsupported.
                    let op = *self.rng.pick(&["*", "+", "-"]);
                    // `* 2^-30` (single) and `* 2^-60` (double) make values in (-1/2, 0), whose
                    // `mod 1` SBCL rounds (review7 1: taken as exact).
                    let lit = if op == "*" {
                        *self.rng.pick(&["2f0", "0.5f0", "-0.5d0", "-4d0", "1f-30", "1d-60"])
                    } else {
                        *self.rng.pick(&["1f0", "-3d0", "0.5f0"])
                    };
                    let lit = match lit {
                        "1f-30" => "0.000000000931322574615478515625f0",
                        "1d-60" => "0.000000000000000000867361737988403547205962240695953369140625d0",
                        "0.5f0" if op != "*" => "2f0",
                        l => l,
                    };
                    self.line(&format!("{r} := {a} {op} {lit};"));
                    if self.rng.chance(50) {
                        // `floor`'s quotient or `mod` of the float, as SBCL rounds them.
                        let m = *self.rng.pick(&["1", "1", "2f0", "-3", "0.5f0", "-1d0"]);
                        let op = *self.rng.pick(&["mod", "mod", "div"]);
                        self.line(&format!("{r} := {r} {op} {m};"));
                    }
                } else {
                    self.line(&format!("{r} := {a} / {b};"));
                }
                let c = self.name("c");
                let x = self.int_operand();
                // `==` tells the float quotients (of `2f0`, `-0.5d0`) from the integers.
                let op = *self.rng.pick(&["<", ">=", "=", "=="]);
                self.line(&format!("{c} := {r} {op} {x};"));
                self.bools.push(c);
            }
            35..=54 if self.depth < 3 => {
                let c = self.branch_cond();
                let (lt, le) = (self.name("then"), self.name("endif"));
                self.line(&format!("if {c} goto {lt};"));
                let saved = (self.ints.clone(), self.bools.clone());
                self.depth += 1;
                self.block(1, 3);
                self.line(&format!("goto {le};"));
                (self.ints, self.bools) = saved.clone();
                self.line(&format!("{lt}:"));
                self.block(1, 3);
                self.depth -= 1;
                (self.ints, self.bools) = saved;
                self.line(&format!("{le}:"));
            }
            55..=59 if self.depth < 2 && self.loops < 2 => {
                self.loops += 1;
                let i = self.name("i");
                let l = self.name("loop");
                // The bound is copied to a protected variable so the body cannot move it.
                let bound = self.name("n");
                let b = if self.rng.chance(50) { self.rng.range(0, 3).to_string() } else { self.int_operand() };
                self.line(&format!("{bound} := {b};"));
                self.counters.push(bound.clone());
                self.line(&format!("{i} := 0;"));
                self.line(&format!("{l}:"));
                let saved = (self.ints.clone(), self.bools.clone());
                self.ints.push(i.clone());
                self.counters.push(i.clone());
                self.depth += 1;
                self.block(1, 3);
                self.depth -= 1;
                (self.ints, self.bools) = saved;
                let c = self.name("c");
                self.line(&format!("{i} := {i} + 1;"));
                self.line(&format!("{c} := {i} < {bound};"));
                self.line(&format!("if {c} goto {l};"));
            }
            60..=72 => {
                let c = if self.rng.chance(50) {
                    self.valid_cond()
                } else if self.rng.chance(70) || self.bools.is_empty() {
                    self.fresh_cond()
                } else {
                    self.bool_operand()
                };
                self.line(&format!("assert {c};"));
            }
            73..=76 => {
                let c = self.fresh_cond();
                self.line(&format!("assume {c};"));
            }
            77..=81 if self.ints.iter().any(|v| !self.counters.contains(v)) => {
                // Shadowing: let, use, unlet.
                let free: Vec<String> = self.ints.iter().filter(|v| !self.counters.contains(v)).cloned().collect();
                let v = self.rng.pick(&free).clone();
                let a = self.int_operand();
                self.line(&format!("let {v} := {a} + 1;"));
                let w = self.name("v");
                let b = self.int_operand();
                self.line(&format!("{w} := {v} * {b};"));
                self.line(&format!("unlet {v};"));
                self.ints.push(w);
            }
            82..=91 if !self.funcs.is_empty() => {
                let (f, n) = self.rng.pick(&self.funcs).clone();
                let args: Vec<String> = (0..n).map(|_| self.int_operand()).collect();
                let v = self.name("v");
                self.line(&format!("{v} := {f}({});", args.join(", ")));
                // Functions that fall off their end return false: then `v` is a bool.
                self.ints.push(v);
            }
            92..=95 if self.rng.chance(25) => {
                // A deliberate error, rarely.
                match self.rng.below(4) {
                    0 => {
                        let b = self.bool_operand();
                        let v = self.name("v");
                        self.line(&format!("{v} := {b} + 1;"));
                    }
                    1 => {
                        let v = self.name("v");
                        self.line(&format!("{v} := undefined_{} + 1;", self.fresh));
                    }
                    2 => {
                        let v = self.name("v");
                        self.line(&format!("{v} := no_such_fn(1);"));
                    }
                    _ => {
                        if let Some((f, n)) = self.funcs.first().cloned() {
                            let args: Vec<String> = (0..n + 1).map(|_| "1".to_string()).collect();
                            self.line(&format!("{f}({});", args.join(", ")));
                        }
                    }
                }
            }
            _ => {
                let v = self.target_int();
                let a = self.int_operand();
                self.line(&format!("{v} := - {a};"));
                self.ints.push(v);
            }
        }
    }
    /// A comparison of a variable (most likely symbolic) with another operand.
    fn branch_cond(&mut self) -> String {
        if self.ints.is_empty() {
            return self.fresh_cond();
        }
        let c = self.name("c");
        let op = *self.rng.pick(&["<", "<=", ">", ">=", "=", "!="]);
        let a = self.rng.pick(&self.ints).clone();
        let b = self.int_operand();
        self.line(&format!("{c} := {a} {op} {b};"));
        c
    }
    /// A condition that holds on every path (if the engine reasons correctly).
    fn valid_cond(&mut self) -> String {
        let a = self.int_operand();
        let v = self.name("v");
        let c = self.name("c");
        match self.rng.below(5) {
            0 => {
                self.line(&format!("{v} := {a} * {a};"));
                self.line(&format!("{c} := {v} >= 0;"));
            }
            1 => {
                let m = self.rng.pick(&["3", "-3", "4"]).to_string();
                self.line(&format!("{v} := {a} mod {m};"));
                let (lo, hi) = if m.starts_with('-') { ("<=", ">") } else { (">=", "<") };
                let w = self.name("c");
                self.line(&format!("{w} := {v} {lo} 0;"));
                self.line(&format!("{c} := {v} {hi} {m};"));
                let d = self.name("c");
                self.line(&format!("{d} := {w} and {c};"));
                return d;
            }
            2 => {
                let m = self.rng.pick(&["2", "-3", "5"]).to_string();
                let q = self.name("v");
                self.line(&format!("{q} := {a} div {m};"));
                self.line(&format!("{v} := {q} * {m};"));
                let r = self.name("v");
                self.line(&format!("{r} := {a} mod {m};"));
                let s = self.name("v");
                self.line(&format!("{s} := {v} + {r};"));
                self.line(&format!("{c} := {s} = {a};"));
            }
            3 => {
                self.line(&format!("{v} := {a} + 1;"));
                self.line(&format!("{c} := {a} < {v};"));
            }
            _ => {
                let b = self.int_operand();
                self.line(&format!("{v} := {a} - {b};"));
                let w = self.name("v");
                self.line(&format!("{w} := {v} + {b};"));
                self.line(&format!("{c} := {w} = {a};"));
            }
        }
        c
    }
    fn target_int(&mut self) -> String {
        let free: Vec<String> = self.ints.iter().filter(|v| !self.counters.contains(v)).cloned().collect();
        if !free.is_empty() && self.rng.chance(30) {
            self.rng.pick(&free).clone()
        } else {
            self.name("x")
        }
    }
    fn block(&mut self, lo: u64, hi: u64) {
        let n = lo + self.rng.below(hi - lo + 1);
        for _ in 0..n {
            self.stmt();
        }
    }
}

pub fn program(rng: &mut Rng) -> Generated {
    let mut g = G {
        rng,
        out: String::new(),
        ints: vec![],
        bools: vec![],
        fresh: 0,
        funcs: vec![],
        depth: 0,
        loops: 0,
        counters: vec![],
    };
    let mut syms = Vec::new();
    let nsyms = 1 + g.rng.below(3);
    for k in 0..nsyms {
        let s = format!("s{k}");
        let lo = g.rng.range(-3, 0);
        let hi = g.rng.range(0, 3);
        g.line(&format!("sym {s} int;"));
        g.line(&format!("b{k} := {s} >= {lo};"));
        g.line(&format!("assume b{k};"));
        g.line(&format!("b{k} := {s} <= {hi};"));
        g.line(&format!("assume b{k};"));
        syms.push((s.clone(), lo, hi));
        g.ints.push(s);
    }
    let mut bool_syms = Vec::new();
    if g.rng.chance(25) {
        g.line("sym p bool;");
        g.bools.push("p".into());
        bool_syms.push("p".to_string());
    }
    let nfuncs = g.rng.below(3);
    let top_ints = g.ints.clone();
    let top_bools = g.bools.clone();
    for fi in 0..nfuncs {
        let f = format!("f{fi}");
        let n = 1 + g.rng.below(2) as usize;
        let params: Vec<String> = (0..n).map(|k| format!("p{k}")).collect();
        g.line(&format!("defun {f}({})", params.join(", ")));
        g.ints = params.clone();
        g.bools = vec![];
        g.depth = 1;
        g.block(1, 4);
        if g.rng.chance(85) {
            let r = g.int_operand();
            g.line(&format!("return {r};"));
        }
        g.line("end defun;");
        g.depth = 0;
        g.funcs.push((f, n));
    }
    g.ints = top_ints;
    g.bools = top_bools;
    g.loops = 0;
    g.block(3, 10);
    if g.rng.chance(60) {
        let c = g.fresh_cond();
        g.line(&format!("assert {c};"));
    }
    Generated { text: g.out, syms, bool_syms }
}
