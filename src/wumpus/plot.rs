//! `seecer table --svg`: the table as a self-contained SVG written here (no plotting crate):
//! time and path count against world size, on log scales, one line per plan and pit count,
//! ours solid and the paper's dashed; and `--ablation --svg`: each configuration's time
//! relative to the first, per cell.

use super::{Cell, PAPER};
use std::fmt::Write;

const COLORS: [&str; 6] = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"];
const SIZES: std::ops::RangeInclusive<u32> = 3..=10;

/// One log-scale panel: its left edge, width, the decades shown, and how to label a tick.
struct Panel {
    x0: f64,
    width: f64,
    lo: i32,
    hi: i32,
    title: &'static str,
    label: fn(i32) -> String,
}

const TOP: f64 = 40.0;
const HEIGHT: f64 = 380.0;

impl Panel {
    fn x(&self, n: u32) -> f64 {
        self.x0 + (n as f64 - 3.0) / 7.0 * self.width
    }
    fn y(&self, v: f64) -> f64 {
        let l = v.max(10f64.powi(self.lo)).log10().clamp(self.lo as f64, self.hi as f64);
        TOP + (self.hi as f64 - l) / (self.hi - self.lo) as f64 * HEIGHT
    }

    fn axes(&self, s: &mut String) {
        let right = self.x0 + self.width;
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-weight=\"bold\">{}</text>",
            self.x0 + self.width / 2.0,
            TOP - 16.0,
            self.title
        );
        for e in self.lo..=self.hi {
            let y = self.y(10f64.powi(e));
            let _ = writeln!(s, "<line x1=\"{}\" y1=\"{y}\" x2=\"{right}\" y2=\"{y}\" stroke=\"#ddd\"/>", self.x0);
            let _ = writeln!(
                s,
                "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>",
                self.x0 - 6.0,
                y + 4.0,
                (self.label)(e)
            );
        }
        for n in SIZES {
            let _ = writeln!(
                s,
                "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{n}×{n}</text>",
                self.x(n),
                TOP + HEIGHT + 18.0
            );
        }
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">world size</text>",
            self.x0 + self.width / 2.0,
            TOP + HEIGHT + 38.0
        );
    }

    fn line(&self, s: &mut String, pts: &[(u32, f64)], color: &str, dashed: bool) {
        let pts: Vec<(f64, f64)> = pts.iter().map(|(n, v)| (self.x(*n), self.y(*v))).collect();
        if pts.len() > 1 {
            let d: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
            let dash = if dashed { " stroke-dasharray=\"5,4\"" } else { "" };
            let _ = writeln!(
                s,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"{color}\" stroke-width=\"2\"{dash}/>",
                d.join(" ")
            );
        }
        for (x, y) in pts {
            let _ = writeln!(s, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"2.5\" fill=\"{color}\"/>");
        }
    }
}

fn time_label(e: i32) -> String {
    if e < 0 {
        format!("{}ms", 10f64.powi(e + 3))
    } else {
        format!("{}s", 10f64.powi(e))
    }
}

fn count_label(e: i32) -> String {
    format!("{}", 10f64.powi(e))
}

/// Time (left) and paths (right) against world size, ours (solid) and the paper's (dashed),
/// one colour per plan and pit count. Cells that timed out have no time point; their path
/// count is not drawn either (it is the count at the timeout, not the plan's).
pub fn svg(cells: &[Cell]) -> String {
    let time = Panel { x0: 70.0, width: 420.0, lo: -3, hi: 5, title: "time", label: time_label };
    let paths = Panel { x0: 580.0, width: 420.0, lo: 0, hi: 6, title: "paths", label: count_label };
    let (w, h) = (1230.0, TOP + HEIGHT + 60.0);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n"
    );
    let _ = writeln!(s, "<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>");
    time.axes(&mut s);
    paths.axes(&mut s);
    let mut legend_y = TOP + 10.0;
    let lx = paths.x0 + paths.width + 20.0;
    for (k, (plan, pits, row)) in PAPER.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        let ours: Vec<&Cell> = SIZES
            .filter_map(|n| {
                cells.iter().find(|c| c.plan == *plan && c.pits == *pits && c.size == n && c.time.is_some())
            })
            .collect();
        if ours.is_empty() {
            continue;
        }
        let our_t: Vec<(u32, f64)> = ours.iter().filter_map(|c| c.time.map(|t| (c.size, t))).collect();
        let our_p: Vec<(u32, f64)> = ours.iter().map(|c| (c.size, c.paths as f64)).collect();
        let paper: Vec<(u32, (f64, u64))> = SIZES.zip(row.iter()).filter_map(|(n, p)| p.map(|p| (n, p))).collect();
        let their_t: Vec<(u32, f64)> = paper.iter().map(|(n, p)| (*n, p.0)).collect();
        let their_p: Vec<(u32, f64)> = paper.iter().map(|(n, p)| (*n, p.1 as f64)).collect();
        time.line(&mut s, &our_t, color, false);
        time.line(&mut s, &their_t, color, true);
        paths.line(&mut s, &our_p, color, false);
        paths.line(&mut s, &their_p, color, true);
        let _ = writeln!(
            s,
            "<line x1=\"{lx}\" y1=\"{legend_y}\" x2=\"{}\" y2=\"{legend_y}\" stroke=\"{color}\" stroke-width=\"2\"/>",
            lx + 24.0
        );
        let _ = writeln!(s, "<text x=\"{}\" y=\"{}\">{plan}, {pits} pits</text>", lx + 30.0, legend_y + 4.0);
        legend_y += 18.0;
    }
    let _ = writeln!(s, "<text x=\"{lx}\" y=\"{}\">solid: seecer</text>", legend_y + 10.0);
    let _ = writeln!(s, "<text x=\"{lx}\" y=\"{}\">dashed: paper (Table I)</text>", legend_y + 28.0);
    s.push_str("</svg>\n");
    s
}

/// One bar group per cell: each configuration's time over the first configuration's (1.0 at
/// the dashed line), from `seecer table --ablation`: `(cell, [(configuration, ratio)])`.
pub fn ablation_svg(rows: &[(String, Vec<(String, f64)>)]) -> String {
    let configs: Vec<&str> = rows.first().map(|r| r.1.iter().map(|(c, _)| c.as_str()).collect()).unwrap_or_default();
    let bar = 14.0;
    let group = bar * configs.len().max(1) as f64 + 24.0;
    let (ml, top, plot_h) = (60.0, 30.0, 300.0);
    let w = ml + group * rows.len().max(1) as f64 + 260.0;
    let h = top + plot_h + 90.0;
    let max = rows.iter().flat_map(|r| r.1.iter().map(|(_, v)| *v)).fold(1.5f64, f64::max).min(10.0);
    let y = |v: f64| top + plot_h - v.min(max) / max * plot_h;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n"
    );
    let _ = writeln!(s, "<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>");
    let mut tick = 0.0;
    while tick <= max + 1e-9 {
        let _ = writeln!(
            s,
            "<line x1=\"{ml}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#ddd\"/>",
            y(tick),
            w - 250.0,
            y(tick)
        );
        let _ =
            writeln!(s, "<text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{tick:.1}×</text>", ml - 6.0, y(tick) + 4.0);
        tick += if max > 4.0 { 1.0 } else { 0.5 };
    }
    let _ = writeln!(
        s,
        "<line x1=\"{ml}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#000\" stroke-dasharray=\"4,3\"/>",
        y(1.0),
        w - 250.0,
        y(1.0)
    );
    for (g, (cell, vals)) in rows.iter().enumerate() {
        let gx = ml + 12.0 + g as f64 * group;
        for (i, (_, v)) in vals.iter().enumerate() {
            let x = gx + i as f64 * bar;
            let _ = writeln!(
                s,
                "<rect x=\"{x:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{}\"><title>{v:.2}</title></rect>",
                y(*v),
                bar - 2.0,
                (top + plot_h - y(*v)).max(0.5),
                COLORS[i % COLORS.len()]
            );
        }
        let cx = gx + bar * vals.len() as f64 / 2.0;
        let _ = writeln!(s, "<text x=\"{cx:.1}\" y=\"{}\" text-anchor=\"middle\">{cell}</text>", top + plot_h + 18.0);
    }
    let lx = w - 240.0;
    for (i, c) in configs.iter().enumerate() {
        let ly = top + 10.0 + i as f64 * 18.0;
        let _ = writeln!(
            s,
            "<rect x=\"{lx}\" y=\"{}\" width=\"12\" height=\"12\" fill=\"{}\"/>",
            ly - 9.0,
            COLORS[i % COLORS.len()]
        );
        let _ = writeln!(s, "<text x=\"{}\" y=\"{ly}\">{c}</text>", lx + 18.0);
    }
    let _ = writeln!(
        s,
        "<text x=\"{ml}\" y=\"{}\">time relative to the first configuration (above 1: slower)</text>",
        top + plot_h + 50.0
    );
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(plan: &str, size: u32, pits: u32, time: Option<f64>, paths: u64) -> Cell {
        Cell {
            plan: plan.into(),
            size,
            pits,
            time,
            paths,
            merged: 0,
            verdict: "verified".into(),
            peak_bytes: None,
            baseline: None,
        }
    }

    /// Ours and the paper's lines in both panels, a timed-out cell left out of both.
    #[test]
    fn the_plot_has_both_panels_and_skips_timeouts() {
        let cells = vec![
            cell("slalom", 3, 0, Some(0.05), 33),
            cell("slalom", 4, 0, Some(0.1), 90),
            cell("slalom", 5, 0, None, 7),
        ];
        let s = svg(&cells);
        assert!(s.starts_with("<svg") && s.ends_with("</svg>\n"));
        assert!(s.contains(">time</text>") && s.contains(">paths</text>"));
        // Ours: time and paths, two points each; the paper's: eight sizes, both panels.
        assert_eq!(s.matches("<polyline").count(), 4, "{s}");
        assert_eq!(s.matches("<circle").count(), 2 + 2 + 8 + 8);
        // A plan and pit count with no cell run is not in the legend.
        assert!(s.contains("slalom, 0 pits") && !s.contains("column-wise, 1 pits"));
    }

    #[test]
    fn the_ablation_plot_has_a_bar_per_configuration_and_cell() {
        let rows = vec![
            ("a".to_string(), vec![("all".to_string(), 1.0), ("none".to_string(), 1.4)]),
            ("b".to_string(), vec![("all".to_string(), 1.0), ("none".to_string(), 20.0)]),
        ];
        let s = ablation_svg(&rows);
        assert_eq!(s.matches("<rect x=").count(), 4 + 2);
        assert!(s.contains("<title>20.00</title>"));
    }
}
