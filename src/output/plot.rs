//! Plots of a map: a filled heat map per measure and layer (PNG and SVG) with a colour bar
//! in user units (position µm; angles deg, as the papers' maps). Plots only draw the values of a [`Map`]; they never
//! compute a bound.
//!
//! What is drawn at a node: the certified upper bound (status `certified` or
//! `budget_exhausted`, both proved). Nodes without a proved bound (not certified, on a
//! singularity) are hatched grey, never coloured; unreachable nodes are plain light grey;
//! outside the region is white. For the built-in 3-RPR the Type 2 singularity circle of
//! radius `sqrt(0.35² + 0.1² − 2·0.35·0.1·cos φ)` is drawn in red. Spherical maps are polar
//! plots: radius θ, angle φ.
//!
//! The text uses DejaVu Sans, embedded (no system fonts needed), laid out by
//! `output/text.rs` with the font's advances, side bearings and kerning.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::ranged1d::{BoldPoints, Ranged};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;

use super::text::{Label, Style, FONT};
use crate::study::map::{Domain, Map, NodeResult};

const FAMILY: &str = "sans-serif";

static REGISTER: Once = Once::new();

/// Why a plot could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The embedded font could not be loaded (a bug).
    #[error("the embedded font cannot be loaded")]
    Font,
    /// Drawing or writing the file failed.
    #[error("{path}: {message}")]
    Draw {
        /// The file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// The map's parameters are unusable.
    #[error("{0}")]
    Map(String),
}

fn register_font() -> Result<(), PlotError> {
    let mut ok = true;
    // plotters' own text (the axes' empty tick labels) needs the font registered; every
    // visible text is a [`Label`].
    REGISTER.call_once(|| {
        ok = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok();
    });
    (ok && super::text::font_ok())
        .then_some(())
        .ok_or(PlotError::Font)
}

/// What a plot shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Quantity {
    /// The certified upper bound of the maximum error.
    Upper,
    /// The direction diagnostic (deg).
    Direction,
}

/// One plot: which measure, layer and quantity.
#[derive(Clone, Debug)]
pub(crate) struct PlotSpec {
    /// Measure index.
    pub measure: usize,
    /// Layer index.
    pub layer: usize,
    /// What is drawn.
    pub quantity: Quantity,
    /// File stem (`position_phi10deg`).
    pub stem: String,
}

/// The layer's value in degrees, as text for titles and file names (`10`, `-2.5`).
pub fn deg_text(rad: f64) -> String {
    let d = (rad.to_degrees() * 1e6).round() / 1e6;
    let d = if d == 0.0 { 0.0 } else { d };
    format!("{d}")
}

/// The plots of a map: one per measure and layer, and one per measure and layer for the
/// direction diagnostic where it was computed.
pub(crate) fn plot_specs(map: &Map) -> Result<Vec<PlotSpec>, PlotError> {
    let domain = map
        .params
        .domain()
        .map_err(|e| PlotError::Map(e.to_string()))?;
    let lname = domain.layer_name();
    let mut out = Vec::new();
    for (mi, m) in map.params.measures.iter().enumerate() {
        for (li, &lv) in domain.layers().iter().enumerate() {
            let tag = format!("{lname}{}deg", deg_text(lv));
            out.push(PlotSpec {
                measure: mi,
                layer: li,
                quantity: Quantity::Upper,
                stem: format!("{m}_{tag}"),
            });
            let has_dir = map.nodes.iter().any(|r| {
                r.node.layer == li
                    && r.measures
                        .get(mi)
                        .is_some_and(|c| c.direction_deg.is_some())
            });
            if has_dir {
                out.push(PlotSpec {
                    measure: mi,
                    layer: li,
                    quantity: Quantity::Direction,
                    stem: format!("{m}_direction_{tag}"),
                });
            }
        }
    }
    Ok(out)
}

/// What a node shows.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shade {
    Value(f64),
    Uncertified,
    Unreachable,
    Outside,
}

fn shade(r: Option<&NodeResult>, mi: usize, q: Quantity) -> Shade {
    let Some(r) = r else { return Shade::Outside };
    if r.refused == Some(crate::study::map::Refusal::Unreachable) {
        return Shade::Unreachable;
    }
    let Some(c) = r.measures.get(mi) else {
        return Shade::Uncertified;
    };
    let v = match q {
        Quantity::Upper => c.plotted(),
        Quantity::Direction => c.direction_deg.filter(|d| d.is_finite()),
    };
    v.map_or(Shade::Uncertified, Shade::Value)
}

/// Viridis, 9 anchors (matplotlib's values).
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The colour of `t` in [0, 1].
pub fn colour(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let k = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

const HATCH_DARK: RGBColor = RGBColor(110, 110, 110);
const HATCH_LIGHT: RGBColor = RGBColor(205, 205, 205);
const UNREACHABLE: RGBColor = RGBColor(225, 225, 225);

/// Unit of a measure in plots: (factor from SI, label).
fn user_unit(si: &str, q: Quantity) -> (f64, &'static str) {
    match (q, si) {
        (Quantity::Direction, _) => (1.0, "deg"),
        (_, "m") => (1e6, "µm"),
        // Degrees, as the papers' maps.
        _ => (180.0 / std::f64::consts::PI, "deg"),
    }
}

/// The node lookup of one layer: `grid × grid`, by (i, j).
struct Layer<'a> {
    n: usize,
    cells: Vec<Option<&'a NodeResult>>,
}

impl<'a> Layer<'a> {
    fn new(map: &'a Map, layer: usize) -> Layer<'a> {
        let n = map.params.grid;
        let mut cells = vec![None; n * n];
        for r in map.nodes.iter().filter(|r| r.node.layer == layer) {
            if r.node.i < n && r.node.j < n {
                cells[r.node.j * n + r.node.i] = Some(r);
            }
        }
        Layer { n, cells }
    }
    fn get(&self, i: usize, j: usize) -> Option<&'a NodeResult> {
        (i < self.n && j < self.n)
            .then(|| self.cells[j * self.n + i])
            .flatten()
    }
}

/// The plotted square (data coordinates, planar: m; polar: deg of θ cos φ, θ sin φ).
fn frame(domain: &Domain) -> ([f64; 2], [f64; 2]) {
    match domain {
        Domain::Planar { region, .. } => {
            let (lo, hi) = region.bbox();
            let span = (hi[0] - lo[0]).max(hi[1] - lo[1]) * 1.04;
            let c = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
            (
                [c[0] - span / 2.0, c[1] - span / 2.0],
                [c[0] + span / 2.0, c[1] + span / 2.0],
            )
        }
        Domain::Polar { theta_max, .. } => {
            let t = theta_max.to_degrees() * 1.1;
            ([-t, -t], [t, t])
        }
    }
}

/// The parts of a polyline inside the box `[lo, hi]` (each segment clipped, Liang–Barsky),
/// as polylines: a curve leaving the box is cut at the frame, never drawn along it.
fn clip_polyline(points: &[(f64, f64)], lo: [f64; 2], hi: [f64; 2]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in points.windows(2) {
        let (p, q) = (w[0], w[1]);
        let d = (q.0 - p.0, q.1 - p.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut inside = true;
        for (num, den) in [
            (p.0 - lo[0], -d.0),
            (hi[0] - p.0, d.0),
            (p.1 - lo[1], -d.1),
            (hi[1] - p.1, d.1),
        ] {
            // The segment is inside where den·t ≤ num.
            if den == 0.0 {
                if num < 0.0 {
                    inside = false;
                }
            } else {
                let t = num / den;
                if den < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
        if !inside || t0 > t1 {
            if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            continue;
        }
        let a = (p.0 + t0 * d.0, p.1 + t0 * d.1);
        let b = (p.0 + t1 * d.0, p.1 + t1 * d.1);
        if cur.last() != Some(&a) {
            if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            cur.push(a);
        }
        cur.push(b);
        if t1 < 1.0 {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out.retain(|piece| piece.len() >= 2);
    out
}

/// The node nearest a data point.
fn node_at<'a>(domain: &Domain, layer: &Layer<'a>, x: f64, y: f64) -> Option<&'a NodeResult> {
    let n = layer.n;
    let m = (n - 1) as f64;
    match domain {
        Domain::Planar { region, .. } => {
            let (lo, hi) = region.bbox();
            let fi = (x - lo[0]) / (hi[0] - lo[0]) * m;
            let fj = (y - lo[1]) / (hi[1] - lo[1]) * m;
            if fi < -0.5 || fj < -0.5 || fi > m + 0.5 || fj > m + 0.5 {
                return None;
            }
            // Each node's cell, half a step each way (outside nodes are not in the layer).
            layer.get(fi.round() as usize, fj.round() as usize)
        }
        Domain::Polar { theta_max, .. } => {
            let theta = x.hypot(y).to_radians();
            let fj = theta / theta_max * m;
            if fj > m + 0.5 {
                return None;
            }
            let j = fj.round() as usize;
            if j == 0 {
                return layer.get(0, 0);
            }
            let phi = y.atan2(x).rem_euclid(std::f64::consts::TAU);
            let i = (phi / std::f64::consts::TAU * n as f64).round() as usize % n;
            layer.get(i, j)
        }
    }
}

fn draw_err<E: std::fmt::Debug>(path: &Path) -> impl Fn(E) -> PlotError + '_ {
    move |e| PlotError::Draw {
        path: path.to_path_buf(),
        message: format!("{e:?}"),
    }
}

/// Size of the plots (pixels).
pub const SIZE: (u32, u32) = (760, 640);

/// Draws every plot of `map` into `dir` as PNG and SVG; returns the file names written.
pub fn plot_map(map: &Map, dir: &Path) -> Result<Vec<String>, PlotError> {
    register_font()?;
    let mut files = Vec::new();
    for s in plot_specs(map)? {
        let png = dir.join(format!("{}.png", s.stem));
        let root = BitMapBackend::new(&png, SIZE).into_drawing_area();
        // Polar cells are wedges: a 2-pixel raster keeps the PNGs small.
        let px = match map.params.domain() {
            Ok(Domain::Polar { .. }) => 2,
            _ => 1,
        };
        draw(map, &s, root, px, &png)?;
        let svg = dir.join(format!("{}.svg", s.stem));
        let root = SVGBackend::new(&svg, SIZE).into_drawing_area();
        draw(map, &s, root, 3, &svg)?;
        files.push(format!("{}.png", s.stem));
        files.push(format!("{}.svg", s.stem));
    }
    Ok(files)
}

/// The colour scale: linear, or logarithmic when the values span more than a factor 30.
#[derive(Clone, Copy, Debug)]
struct Scale {
    vmin: f64,
    vmax: f64,
    log: bool,
}

impl Scale {
    fn new(vmin: f64, vmax: f64) -> Scale {
        Scale {
            vmin,
            vmax,
            log: vmin > 0.0 && vmax / vmin > 30.0,
        }
    }
    /// Position in [0, 1] of `v`.
    fn t(&self, v: f64) -> f64 {
        if self.log {
            (v / self.vmin).ln() / (self.vmax / self.vmin).ln()
        } else {
            (v - self.vmin) / (self.vmax - self.vmin)
        }
    }
    /// Round tick values inside the range.
    fn ticks(&self) -> Vec<f64> {
        let mut out = Vec::new();
        if self.log {
            let (e0, e1) = (
                self.vmin.log10().floor() as i32,
                self.vmax.log10().ceil() as i32,
            );
            for mant in [&[1.0, 2.0, 5.0][..], &[1.0]] {
                out.clear();
                for e in e0..=e1 {
                    for m in mant {
                        let v = m * 10f64.powi(e);
                        if v >= self.vmin && v <= self.vmax {
                            out.push(v);
                        }
                    }
                }
                if out.len() <= 12 {
                    break;
                }
            }
        } else {
            let step = self.step();
            let mut k = (self.vmin / step).ceil();
            while k * step <= self.vmax * (1.0 + 1e-12) && out.len() < 20 {
                out.push(k * step);
                k += 1.0;
            }
        }
        out
    }
    fn step(&self) -> f64 {
        let raw = (self.vmax - self.vmin) / 8.0;
        let p = 10f64.powf(raw.log10().floor());
        [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .map(|m| m * p)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * p)
    }
    fn label(&self, v: f64) -> String {
        let q = if self.log { v } else { self.step() };
        let dec = (-q.log10().floor()).clamp(0.0, 12.0) as usize;
        let t = format!("{v:.dec$}");
        if t.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            t.trim_start_matches('-').to_string()
        } else {
            t
        }
    }
}

/// `part / whole` in percent, two decimals, never rounded up to 100 (or down to 0).
fn share_pct(part: usize, whole: usize) -> String {
    let p = 100.0 * part as f64 / whole.max(1) as f64;
    let t = format!("{p:.2}");
    if part < whole && t == "100.00" {
        "99.99".into()
    } else if part > 0 && t == "0.00" {
        "0.01".into()
    } else {
        t
    }
}

/// Axis tick labels (`dec` decimals) without a negative zero.
fn axis_label(v: f64, dec: usize) -> String {
    let t = format!("{v:.dec$}");
    if t.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        t.trim_start_matches('-').to_string()
    } else {
        t
    }
}

/// Draws one plot; `px` is the raster cell in pixels (1 for bitmaps; larger for SVG, whose
/// cells are rectangles merged along rows).
fn draw<DB: DrawingBackend>(
    map: &Map,
    s: &PlotSpec,
    root: DrawingArea<DB, Shift>,
    px: i32,
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let is_svg = path.extension().is_some_and(|e| e == "svg");
    let domain = map
        .params
        .domain()
        .map_err(|e| PlotError::Map(e.to_string()))?;
    let layer = Layer::new(map, s.layer);
    let lv = domain.layers()[s.layer];
    let (factor, unit) = user_unit(&map.params.measure_units[s.measure], s.quantity);
    let shades: Vec<Shade> = layer
        .cells
        .iter()
        .map(|r| shade(*r, s.measure, s.quantity))
        .collect();
    let vals = shades.iter().filter_map(|v| match v {
        Shade::Value(x) => Some(x * factor),
        _ => None,
    });
    let (mut vmin, mut vmax) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !(vmin <= vmax) {
        (vmin, vmax) = (0.0, 1.0);
    }
    if vmax - vmin <= 1e-9 * vmax.abs().max(1e-300) {
        let d = (vmax.abs() * 1e-3).max(1e-12);
        vmin -= d;
        vmax += d;
    }
    let scale = Scale::new(vmin, vmax);
    let nodes_here = layer.cells.iter().filter(|c| c.is_some()).count();
    let certified = layer
        .cells
        .iter()
        .flatten()
        .filter(|r| {
            r.measures
                .get(s.measure)
                .is_some_and(|c| c.status == crate::solve::bnb::Status::Certified)
        })
        .count();
    let uncert = shades.iter().filter(|v| **v == Shade::Uncertified).count();
    let unreachable = shades.iter().filter(|v| **v == Shade::Unreachable).count();
    let measure = &map.params.measures[s.measure];
    let lname = match domain {
        Domain::Planar { .. } => "φ",
        Domain::Polar { .. } => "σ",
    };
    let what = match s.quantity {
        Quantity::Upper => format!("max {measure} error, certified upper bound"),
        Quantity::Direction => format!("{measure}: direction variation of ∂X/∂q (max over joints)"),
    };
    root.fill(&WHITE).map_err(&err)?;
    let title = format!("{}: {what}, {lname} = {}°", map.params.robot, deg_text(lv));
    // The title, centred at the top (where plotters' `titled` put it).
    let (top, root) = root.split_vertically(25);
    top.draw(&Label::new(
        title,
        (SIZE.0 as i32 / 2, 5),
        Style::new(19.0).pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(&err)?;
    let (lo, hi) = frame(&domain);
    // The built-in 3-RPR's Type 2 singularity circle, clipped to the frame (only what lies
    // inside is drawn; none of it may).
    let singular: Vec<Vec<(f64, f64)>> = match &domain {
        Domain::Planar { .. } if map.params.robot == "3rpr" => {
            let r = (0.35f64 * 0.35 + 0.1 * 0.1 - 2.0 * 0.35 * 0.1 * lv.cos()).sqrt();
            let circle: Vec<(f64, f64)> = (0..=720)
                .map(|k| {
                    let a = (k as f64 / 2.0).to_radians();
                    (r * a.cos(), r * a.sin())
                })
                .collect();
            clip_polyline(&circle, lo, hi)
        }
        _ => Vec::new(),
    };
    let circle_note = match &domain {
        Domain::Planar { .. } if map.params.robot == "3rpr" => {
            if singular.is_empty() {
                "; Type 2 singularity circle outside the plot"
            } else {
                "; red: Type 2 singularity circle"
            }
        }
        _ => "",
    };
    let foot = format!(
        "{nodes_here} nodes, {certified} certified ({}%); hatched: no proved bound ({uncert}); \
         light grey: unreachable ({unreachable}){circle_note}",
        share_pct(certified, nodes_here),
    );
    // A second line below the counts over all sources.
    let bottom_h = if map.params.sources.is_some() { 68 } else { 50 };
    let (main, bottom) = root.split_vertically(SIZE.1 as i32 - bottom_h);
    bottom
        .draw(&Label::new(foot, (12, 14), Style::new(13.0)))
        .map_err(&err)?;
    if let Some(src) = &map.params.sources {
        let line = format!(
            "bounds over all error sources: actuators, {} tolerances, {} clearances",
            src.tolerances.len(),
            src.clearances.len()
        );
        bottom
            .draw(&Label::new(line, (12, 32), Style::new(13.0)))
            .map_err(&err)?;
    }
    // A square plotting area: the left part is as wide as the plot is high, plus the labels.
    let main_h = main.dim_in_pixel().1 as i32;
    let (left, right) = main.split_horizontally((main_h + 20).min(SIZE.0 as i32 - 150));
    let (xd, yd) = match domain {
        Domain::Planar { .. } => ("x (m)", "y (m)"),
        Domain::Polar { .. } => ("θ cos φ (deg)", "θ sin φ (deg)"),
    };
    let axis_dec = match domain {
        Domain::Planar { .. } => 2,
        Domain::Polar { .. } => 0,
    };
    let mut chart = ChartBuilder::on(&left)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(lo[0]..hi[0], lo[1]..hi[1])
        .map_err(&err)?;
    // The axes by plotters; their ticks and labels here, where plotters puts them (ticks of
    // 5 px at plotters' key points, labels 10 px from the axis, descriptions at the far edge
    // of the label areas), the labels as [`Label`]s.
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(0)
        .y_labels(0)
        .draw()
        .map_err(&err)?;
    {
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        let b = left.get_base_pixel();
        let at = |x: f64, y: f64| {
            let p = chart.backend_coord(&(x, y));
            (p.0 - b.0, p.1 - b.1)
        };
        let label = Style::new(13.0);
        for v in chart.as_coord_spec().x_spec().key_points(BoldPoints(11)) {
            let (px, _) = at(v, lo[1]);
            let y = yr.end - b.1;
            left.draw(&PathElement::new(
                [(px, y), (px, y + 5)],
                BLACK.stroke_width(1),
            ))
            .map_err(&err)?;
            let l = Label::new(
                axis_label(v, axis_dec),
                (px, yr.end - b.1 + 10),
                label.pos(Pos::new(HPos::Center, VPos::Top)),
            );
            left.draw(&l).map_err(&err)?;
        }
        for v in chart.as_coord_spec().y_spec().key_points(BoldPoints(11)) {
            let (_, py) = at(lo[0], v);
            let x = xr.start - b.0 - 1;
            left.draw(&PathElement::new(
                [(x - 5, py), (x, py)],
                BLACK.stroke_width(1),
            ))
            .map_err(&err)?;
            let l = Label::new(
                axis_label(v, axis_dec),
                (xr.start - b.0 - 10, py),
                label.pos(Pos::new(HPos::Right, VPos::Center)),
            );
            left.draw(&l).map_err(&err)?;
        }
        let (cx, cy) = ((xr.start + xr.end) / 2 - b.0, (yr.start + yr.end) / 2 - b.1);
        let desc = Style::new(14.0);
        left.draw(&Label::new(
            xd,
            (cx, yr.end - b.1 + 40),
            desc.pos(Pos::new(HPos::Center, VPos::Bottom)),
        ))
        .map_err(&err)?;
        left.draw(&Label::new(
            yd,
            (xr.start - b.0 - 60, cy),
            desc.pos(Pos::new(HPos::Center, VPos::Top)).upwards(),
        ))
        .map_err(&err)?;
    }
    // The raster, in backend pixels.
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let (w, h) = ((xr.end - xr.start) as f64, (yr.end - yr.start) as f64);
    let nx = (xr.end - xr.start) / px;
    let ny = (yr.end - yr.start) / px;
    let base = root.get_base_pixel();
    for cy in 0..ny {
        let mut run: Option<(i32, RGBColor)> = None;
        let row_y = yr.start + cy * px;
        let flush = |run: Option<(i32, RGBColor)>, end: i32| -> Result<(), PlotError> {
            if let Some((start, c)) = run {
                let (x0, y0) = (xr.start + start * px - base.0, row_y - base.1);
                if !is_svg && px == 1 && end - start == 1 {
                    root.draw_pixel((x0, y0), &c).map_err(&err)?;
                } else {
                    root.draw(&Rectangle::new(
                        [(x0, y0), (xr.start + end * px - base.0, y0 + px)],
                        c.filled(),
                    ))
                    .map_err(&err)?;
                }
            }
            Ok(())
        };
        for cx in 0..nx {
            let x = lo[0] + (cx as f64 * px as f64 + 0.5 * px as f64) / w * (hi[0] - lo[0]);
            let y = hi[1] - (cy as f64 * px as f64 + 0.5 * px as f64) / h * (hi[1] - lo[1]);
            let node = node_at(&domain, &layer, x, y);
            let c = match shade(node, s.measure, s.quantity) {
                Shade::Outside => None,
                Shade::Unreachable => Some(UNREACHABLE),
                Shade::Uncertified => {
                    let stripe = ((cx * px + cy * px) / 4) % 2 == 0;
                    Some(if stripe { HATCH_DARK } else { HATCH_LIGHT })
                }
                Shade::Value(v) => {
                    let t = scale.t(v * factor);
                    // Quantised (SVG: 64 levels, so that rows merge into few rectangles;
                    // PNG: 128, so that the files stay small).
                    let levels = if is_svg { 63.0 } else { 127.0 };
                    let t = (t * levels).round() / levels;
                    Some(colour(t))
                }
            };
            match (run, c) {
                (Some((_, rc)), Some(c)) if rc == c => {}
                _ => {
                    flush(run, cx)?;
                    run = c.map(|c| (cx, c));
                }
            }
        }
        flush(run, nx)?;
    }
    // Overlays.
    match &domain {
        Domain::Planar { .. } => {
            for piece in singular {
                chart
                    .draw_series(LineSeries::new(piece, RED.stroke_width(2)))
                    .map_err(&err)?;
            }
        }
        Domain::Polar { theta_max, .. } => {
            let tm = theta_max.to_degrees();
            let grey = RGBColor(40, 40, 40);
            for k in 1..=4 {
                let r = tm * k as f64 / 4.0;
                let circle = (0..=360).map(move |a| {
                    let a = (a as f64).to_radians();
                    (r * a.cos(), r * a.sin())
                });
                chart
                    .draw_series(LineSeries::new(circle, grey.stroke_width(1)))
                    .map_err(&err)?;
            }
            for k in 0..12 {
                let a = (30.0 * k as f64).to_radians();
                chart
                    .draw_series(LineSeries::new(
                        [(0.0, 0.0), (tm * a.cos(), tm * a.sin())],
                        grey.stroke_width(1),
                    ))
                    .map_err(&err)?;
                let (lx, ly) = (1.055 * tm * a.cos(), 1.055 * tm * a.sin());
                chart
                    .draw_series(std::iter::once(Label::new(
                        format!("{}°", 30 * k),
                        (lx, ly),
                        Style::new(12.0)
                            .color(grey)
                            .pos(Pos::new(HPos::Center, VPos::Center)),
                    )))
                    .map_err(&err)?;
            }
        }
    }
    // The colour bar, drawn by hand (linear or logarithmic ticks).
    let (bw, bh) = right.dim_in_pixel();
    let (x0, x1) = (12i32, 42i32);
    let (y0, y1) = (40i32, bh as i32 - 40);
    let _ = bw;
    let steps = if is_svg { 128 } else { y1 - y0 };
    for k in 0..steps {
        let ya = y1 - (k + 1) * (y1 - y0) / steps;
        let yb = y1 - k * (y1 - y0) / steps;
        let t = (k as f64 + 0.5) / steps as f64;
        right
            .draw(&Rectangle::new([(x0, ya), (x1, yb)], colour(t).filled()))
            .map_err(&err)?;
    }
    right
        .draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))
        .map_err(&err)?;
    let label_style = Style::new(13.0).pos(Pos::new(HPos::Left, VPos::Center));
    for v in scale.ticks() {
        let y = y1 - (scale.t(v) * (y1 - y0) as f64).round() as i32;
        right
            .draw(&PathElement::new(
                [(x1, y), (x1 + 5, y)],
                BLACK.stroke_width(1),
            ))
            .map_err(&err)?;
        right
            .draw(&Label::new(scale.label(v), (x1 + 8, y), label_style))
            .map_err(&err)?;
    }
    right
        .draw(&Label::new(unit, (x0, y0 - 26), Style::new(15.0)))
        .map_err(&err)?;
    if scale.log {
        right
            .draw(&Label::new("log scale", (x0, y1 + 10), Style::new(12.0)))
            .map_err(&err)?;
    }
    root.present().map_err(&err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_are_clipped_to_the_frame_not_clamped() {
        let (lo, hi) = ([-1.0, -1.0], [1.0, 1.0]);
        // Wholly inside: one piece, as given.
        let p = [(0.0, 0.0), (0.5, 0.0), (0.5, 0.5)];
        assert_eq!(clip_polyline(&p, lo, hi), vec![p.to_vec()]);
        // Wholly outside: nothing (not a line along the frame).
        assert!(clip_polyline(&[(2.0, 0.0), (2.0, 3.0), (3.0, 3.0)], lo, hi).is_empty());
        // Out, in, out: one piece cut at the frame.
        let c = clip_polyline(&[(-2.0, 0.0), (0.0, 0.0), (2.0, 0.0)], lo, hi);
        assert_eq!(c, vec![vec![(-1.0, 0.0), (0.0, 0.0), (1.0, 0.0)]]);
        // In, out, in: two pieces.
        let c = clip_polyline(&[(0.0, 0.0), (0.0, 3.0), (0.5, 0.0)], lo, hi);
        assert_eq!(c.len(), 2);
        assert!(c
            .iter()
            .flatten()
            .all(|&(x, y)| x.abs() <= 1.0 && y.abs() <= 1.0));
        // A circle of radius 1.25 about a frame of half-width 1: four corner arcs, every
        // point inside.
        let circle: Vec<(f64, f64)> = (0..=720)
            .map(|k| {
                let a = (k as f64 / 2.0).to_radians();
                (1.25 * a.cos(), 1.25 * a.sin())
            })
            .collect();
        let c = clip_polyline(&circle, lo, hi);
        assert_eq!(c.len(), 4);
        assert!(c
            .iter()
            .flatten()
            .all(|&(x, y)| x.abs() <= 1.0 + 1e-12 && y.abs() <= 1.0 + 1e-12));
    }

    #[test]
    fn colours_run_from_viridis_start_to_end() {
        assert_eq!(colour(0.0), RGBColor(68, 1, 84));
        assert_eq!(colour(1.0), RGBColor(253, 231, 37));
        assert_eq!(colour(f64::NAN), colour(0.0));
        assert_eq!(colour(0.5), RGBColor(33, 144, 141));
    }

    #[test]
    fn scales_and_ticks() {
        let s = Scale::new(11.2, 17.3);
        assert!(!s.log);
        assert_eq!(s.ticks(), vec![12.0, 13.0, 14.0, 15.0, 16.0, 17.0]);
        assert_eq!(s.label(12.0), "12");
        assert_eq!(s.t(11.2), 0.0);
        assert_eq!(s.t(17.3), 1.0);
        let l = Scale::new(40.0, 5500.0);
        assert!(l.log);
        assert_eq!(
            l.ticks(),
            vec![50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0, 5000.0]
        );
        assert!((l.t(40.0 * (5500.0f64 / 40.0).sqrt()) - 0.5).abs() < 1e-12);
        let z = Scale::new(-0.001, 0.0021);
        assert!(z.ticks().contains(&0.0));
        assert_eq!(z.label(0.0), "0.0000");
    }

    #[test]
    fn shares_never_round_to_all_or_nothing() {
        assert_eq!(share_pct(6479, 6481), "99.97");
        assert_eq!(share_pct(99_999, 100_000), "99.99");
        assert_eq!(share_pct(1, 100_000), "0.01");
        assert_eq!(share_pct(5, 5), "100.00");
        assert_eq!(share_pct(0, 0), "0.00");
    }

    #[test]
    fn degree_text() {
        assert_eq!(deg_text(10f64.to_radians()), "10");
        assert_eq!(deg_text(0.0), "0");
        assert_eq!(deg_text(-0.0), "0");
        assert_eq!(deg_text(-2.5f64.to_radians()), "-2.5");
    }
}
