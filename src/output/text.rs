//! Text in the plots, laid out with the embedded font's advances, left side bearings and
//! kerning, at sub-pixel pen positions.
//!
//! plotters' own text (its `ab_glyph` feature) places every glyph's bitmap at the pen
//! position without the glyph's left side bearing, and truncates the pen to whole pixels, so
//! the letters of a word are unevenly spaced ("ma x", "n odes"). [`Label`] draws through the
//! same backend call (`draw_text`) with a text style of its own: bitmaps get glyphs rasterised
//! here; SVG keeps its `<text>` elements (the viewer lays them out).

use std::sync::OnceLock;

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use plotters::element::{Drawable, PointCollection};
use plotters::style::text_anchor::Pos;
use plotters::style::{Color, FontFamily, FontStyle, FontTransform, RGBColor};
use plotters_backend::{
    BackendColor, BackendCoord, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// DejaVu Sans (Bitstream Vera licence, `fonts/DejaVu-LICENSE.txt`).
pub(super) static FONT: &[u8] = include_bytes!("fonts/DejaVuSans.ttf");

/// The family name the SVG files name (as plotters' own text did).
const FAMILY: &str = "sans-serif";

/// The embedded font (`None`: it cannot be parsed, a bug reported by [`font`]'s callers).
fn font() -> Option<&'static FontRef<'static>> {
    static PARSED: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    PARSED
        .get_or_init(|| FontRef::try_from_slice(FONT).ok())
        .as_ref()
}

/// Whether the embedded font can be used.
pub(crate) fn font_ok() -> bool {
    font().is_some()
}

/// The embedded font could not be parsed.
#[derive(Debug, thiserror::Error)]
#[error("the embedded font cannot be loaded")]
pub(crate) struct FontMissing;

/// A text style: size in pixels (the font's ascent minus descent, as plotters' sizes), colour,
/// anchor and rotation.
#[derive(Clone, Copy)]
pub(crate) struct Style {
    size: f64,
    color: RGBColor,
    anchor: Pos,
    /// Turned a quarter anticlockwise (reading upwards: the y axis' description).
    upwards: bool,
}

impl Style {
    pub(crate) fn new(size: f64) -> Style {
        Style {
            size,
            color: RGBColor(0, 0, 0),
            anchor: Pos::default(),
            upwards: false,
        }
    }
    pub(crate) fn color(self, color: RGBColor) -> Style {
        Style { color, ..self }
    }
    pub(crate) fn pos(self, anchor: Pos) -> Style {
        Style { anchor, ..self }
    }
    pub(crate) fn upwards(self) -> Style {
        Style {
            upwards: true,
            ..self
        }
    }
}

/// Pen positions: the glyphs of `text` at scale `size` on a baseline at y = ascent, and the
/// advance width of the whole text.
fn layout(font: &FontRef<'static>, size: f64, text: &str) -> (Vec<ab_glyph::Glyph>, f32) {
    let scaled = font.as_scaled(PxScale::from(size as f32));
    let ascent = scaled.ascent();
    let mut x = 0f32;
    let mut prev = None;
    let mut out = Vec::new();
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            x += scaled.kern(p, id);
        }
        out.push(id.with_scale_and_position(scaled.scale(), point(x, ascent)));
        x += scaled.h_advance(id);
        prev = Some(id);
    }
    (out, x)
}

/// The width of `text` in pixels at `size` (0 without the font).
#[cfg(test)]
fn width(size: f64, text: &str) -> f64 {
    font().map_or(0.0, |f| f64::from(layout(f, size, text).1))
}

impl BackendTextStyle for Style {
    type FontError = FontMissing;

    fn color(&self) -> BackendColor {
        self.color.to_backend_color()
    }
    fn size(&self) -> f64 {
        self.size
    }
    fn transform(&self) -> FontTransform {
        if self.upwards {
            FontTransform::Rotate270
        } else {
            FontTransform::None
        }
    }
    fn style(&self) -> FontStyle {
        FontStyle::Normal
    }
    fn anchor(&self) -> Pos {
        self.anchor
    }
    fn family(&self) -> FontFamily<'_> {
        FontFamily::Name(FAMILY)
    }
    fn layout_box(&self, text: &str) -> Result<((i32, i32), (i32, i32)), FontMissing> {
        let f = font().ok_or(FontMissing)?;
        let scaled = f.as_scaled(PxScale::from(self.size as f32));
        let (_, w) = layout(f, self.size, text);
        let h = scaled.ascent() - scaled.descent();
        Ok(((0, 0), (w.round() as i32, h.round() as i32)))
    }
    fn draw<E, D: FnMut(i32, i32, BackendColor) -> Result<(), E>>(
        &self,
        text: &str,
        pos: BackendCoord,
        mut draw: D,
    ) -> Result<Result<(), E>, FontMissing> {
        let f = font().ok_or(FontMissing)?;
        let base = self.color.to_backend_color();
        let (glyphs, _) = layout(f, self.size, text);
        for g in glyphs {
            let Some(o) = f.outline_glyph(g) else {
                continue; // a space
            };
            let b = o.px_bounds();
            let (x0, y0) = (b.min.x as i32, b.min.y as i32);
            let mut px = Vec::new();
            o.draw(|x, y, c| {
                if c > 0.0 {
                    px.push((x as i32 + x0, y as i32 + y0, c));
                }
            });
            for (x, y, c) in px {
                let color = BackendColor {
                    alpha: base.alpha * f64::from(c.min(1.0)),
                    rgb: base.rgb,
                };
                if let Err(e) = draw(pos.0 + x, pos.1 + y, color) {
                    return Ok(Err(e));
                }
            }
        }
        Ok(Ok(()))
    }
}

/// A text element at a point (of any coordinate system the drawing area maps).
pub(crate) struct Label<C> {
    text: String,
    at: C,
    style: Style,
}

impl<C> Label<C> {
    pub(crate) fn new(text: impl Into<String>, at: C, style: Style) -> Label<C> {
        Label {
            text: text.into(),
            at,
            style,
        }
    }
}

impl<'a, C: 'a> PointCollection<'a, C> for &'a Label<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for Label<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        match pos.next() {
            Some(p) => backend.draw_text(&self.text, &self.style, p),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glyphs_advance_by_the_fonts_metrics() {
        let f = font().expect("the embedded font parses");
        // Pen positions strictly increase and the text's width is the sum of the advances
        // (plus kerning): "max" is as wide as "m", "a", "x" laid end to end.
        let (g, w) = layout(f, 19.0, "max");
        assert_eq!(g.len(), 3);
        assert!(
            g[0].position.x == 0.0 && g[1].position.x > 0.0 && g[2].position.x > g[1].position.x
        );
        let sum = width(19.0, "m") + width(19.0, "a") + width(19.0, "x");
        assert!((f64::from(w) - sum).abs() < 1.0, "{w} vs {sum}");
        // Ink gaps between letters follow the font, not the bitmap's left edge: the gap
        // between the ink of "a" and of "x" is under 3 px at 19 px (plotters' own text
        // drew "ma x").
        let ink = |i: usize| f.outline_glyph(g[i].clone()).unwrap().px_bounds();
        let gap = ink(2).min.x - ink(1).max.x;
        assert!(gap < 3.0, "gap {gap}");
        assert!(gap > -2.0, "gap {gap}");
        assert!(width(13.0, "") == 0.0);
    }
}
