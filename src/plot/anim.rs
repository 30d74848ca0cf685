//! A colony run as an animated GIF: one frame per recorded epoch with the map, the pheromone as a
//! heat map, the ants' routes of that epoch, the best route so far, the start and target, a legend
//! and the epoch number.
//!
//! [`Recorder`] is an [`Observer`] that keeps what a frame needs, already reduced to the picture's
//! resolution (a map larger than [`MAX_MAP_PX`] cells a side is pooled into blocks of cells, one
//! pixel each), so that a long run on a large map stays small in memory; [`Recorder::gif`] draws
//! the frames (with `plotters`, in the colours of [`super::draw_map`]) and encodes them with the
//! `gif` crate on a fixed palette.

use std::collections::HashMap;

use plotters::prelude::*;

use super::map::log_range;
use super::marks::draw_marker_px;
use super::{Area, FONT, INFLATED, INK, Key, MarkerShape, OBSTACLE, PlotError, draw_err, draw_legend, heat};
use crate::aco::{Control, EpochRecord, Observer};
use crate::map::{CSpace, Cell, GridMap};

/// The most pixels a side of the map takes in a frame; larger maps are pooled.
pub const MAX_MAP_PX: usize = 512;
/// The most pixels a cell takes in a frame (small maps are enlarged up to this).
pub const MAX_CELL_PX: usize = 12;
/// The most frames of an animation by default ([`AnimOptions::max_frames`]).
pub const DEFAULT_MAX_FRAMES: usize = 120;
/// Heat levels of the palette.
const HEAT_LEVELS: usize = 192;
/// The most ants' routes drawn in one frame.
const MAX_ANTS_DRAWN: usize = 40;
/// Width of the legend column in pixels.
const LEGEND_W: usize = 190;
/// Height of the title strip in pixels.
const TITLE_H: usize = 26;

/// How an animation is recorded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AnimOptions {
    /// A frame every this many epochs (at least 1); the last epoch always has one.
    pub every: usize,
    /// The most frames: when the run's epochs would give more, frames are spaced further apart.
    pub max_frames: usize,
    /// Delay between frames in hundredths of a second.
    pub delay_cs: u16,
}

impl Default for AnimOptions {
    fn default() -> Self {
        Self { every: 1, max_frames: DEFAULT_MAX_FRAMES, delay_cs: 12 }
    }
}

impl AnimOptions {
    /// The spacing of frames for a run of at most `epochs` epochs: `every`, or wider so that no
    /// more than `max_frames` frames are drawn (the last epoch's frame included).
    #[must_use]
    pub fn spacing(&self, epochs: usize) -> usize {
        let cap = self.max_frames.max(2) - 1;
        self.every.max(1).max(epochs.div_ceil(cap))
    }
}

/// One recorded epoch.
#[derive(Clone, Debug)]
struct Frame {
    epoch: usize,
    /// A heat level per block (`u8::MAX` where no free cell is).
    heat: Vec<u8>,
    ants: Vec<Vec<Cell>>,
    best: Vec<Cell>,
    best_cost: Option<f64>,
}

/// Records a run for [`Recorder::gif`]; pass it as the run's observer (with
/// `Params::keep_routes` on, or the frames have no ants' routes).
#[derive(Clone, Debug)]
pub struct Recorder {
    map: GridMap,
    free: Vec<bool>,
    every: usize,
    delay_cs: u16,
    /// Cells per block side (1 unless the map is larger than [`MAX_MAP_PX`]).
    block: usize,
    /// Pixels per block side.
    px: usize,
    pending: Option<Vec<u8>>,
    frames: Vec<Frame>,
    last: Option<Frame>,
    best: Option<(f64, Vec<Cell>)>,
}

impl Recorder {
    /// A recorder for a run on `map` (its C-space `cs`) of at most `epochs` epochs.
    #[must_use]
    pub fn new(map: &GridMap, cs: &CSpace, epochs: usize, opts: &AnimOptions) -> Self {
        let side = map.width().max(map.height()).max(1);
        let block = side.div_ceil(MAX_MAP_PX);
        let px = if block > 1 { 1 } else { (MAX_MAP_PX / side).clamp(1, MAX_CELL_PX) };
        Self {
            map: map.clone(),
            free: cs.free_mask().to_vec(),
            every: opts.spacing(epochs),
            delay_cs: opts.delay_cs.max(1),
            block,
            px,
            pending: None,
            frames: Vec::new(),
            last: None,
            best: None,
        }
    }

    /// The blocks across and down.
    fn blocks(&self) -> (usize, usize) {
        (self.map.width().div_ceil(self.block), self.map.height().div_ceil(self.block))
    }

    /// How many frames [`Recorder::gif`] draws.
    #[must_use]
    pub fn frame_count(&self) -> usize {
        self.frames.len()
            + usize::from(self.last.as_ref().is_some_and(|l| self.frames.last().is_none_or(|f| f.epoch != l.epoch)))
    }

    /// The field reduced to heat levels per block (the highest value of the block's free cells).
    fn heat_levels(&self, tau: &[f64]) -> Vec<u8> {
        let (bw, bh) = self.blocks();
        let w = self.map.width();
        let (lo, hi) = log_range(tau, &self.free, self.map.obstacles());
        let mut out = vec![u8::MAX; bw * bh];
        for (i, &t) in tau.iter().enumerate() {
            if !self.free[i] {
                continue;
            }
            let v = (t.max(1e-12).ln() - lo) / (hi - lo).max(1e-9);
            let level = (v.clamp(0.0, 1.0) * (HEAT_LEVELS - 1) as f64).round() as u8;
            let b = (i / w / self.block) * bw + (i % w) / self.block;
            if out[b] == u8::MAX || level > out[b] {
                out[b] = level;
            }
        }
        out
    }

    /// The frames drawn and encoded as an animated GIF (looping; the last frame held 2 s).
    ///
    /// # Errors
    /// [`PlotError::Empty`] when no epoch was recorded, [`PlotError::Draw`] or
    /// [`PlotError::Encode`] when drawing or encoding fails.
    pub fn gif(&self) -> Result<Vec<u8>, PlotError> {
        super::ensure_font()?;
        let mut frames: Vec<&Frame> = self.frames.iter().collect();
        if let Some(l) = &self.last
            && frames.last().is_none_or(|f| f.epoch != l.epoch)
        {
            frames.push(l);
        }
        if frames.is_empty() {
            return Err(PlotError::Empty("no epoch was recorded".into()));
        }
        let (bw, bh) = self.blocks();
        let (mw, mh) = (bw * self.px, bh * self.px);
        let (w, h) = (mw + LEGEND_W, (mh + TITLE_H).max(TITLE_H + 190));
        let palette = GifPalette::new(palette_colours());
        let count = frames.len();
        let delay = |n: usize| if n + 1 == count { 200 } else { self.delay_cs };
        encode_gif((w, h), &palette, count, delay, |rgb, n| self.draw_frame(rgb, (w, h), frames[n], (n, count)))
    }

    /// Draws frame `f` on the RGB buffer `rgb` of `size` pixels.
    fn draw_frame(
        &self,
        rgb: &mut [u8],
        size: (usize, usize),
        f: &Frame,
        nth: (usize, usize),
    ) -> Result<(), PlotError> {
        let (w, _) = size;
        self.paint_cells(rgb, w, f);
        let root: Area<'_> = BitMapBackend::with_buffer(rgb, (size.0 as u32, size.1 as u32)).into_drawing_area();
        let font = (FONT, 15).into_font().color(&INK);
        let cost = f.best_cost.map_or_else(|| "no route yet".to_string(), |c| format!("best cost {c:.3}"));
        let title = format!("{}: epoch {} (frame {} of {}), {cost}", self.map.name(), f.epoch + 1, nth.0 + 1, nth.1);
        root.draw(&Text::new(title, (6, 5), font)).map_err(draw_err)?;
        let centre = |c: Cell| {
            let p = |v: i32| ((v.max(0) as usize / self.block) * self.px) as i32 + (self.px as i32) / 2;
            (p(c.0), p(c.1) + TITLE_H as i32)
        };
        let ant_style = ShapeStyle { color: ANT.mix(0.55), filled: false, stroke_width: 1 };
        for ant in f.ants.iter().take(MAX_ANTS_DRAWN) {
            root.draw(&PathElement::new(ant.iter().map(|&c| centre(c)).collect::<Vec<_>>(), ant_style))
                .map_err(draw_err)?;
        }
        let best_w = if self.px >= 4 { 3 } else { 2 };
        root.draw(&PathElement::new(f.best.iter().map(|&c| centre(c)).collect::<Vec<_>>(), BEST.stroke_width(best_w)))
            .map_err(draw_err)?;
        let r = (self.px as i32 / 2 + 2).clamp(4, 7);
        draw_marker_px(&root, MarkerShape::Circle, super::GREEN, centre(self.map.start()), r)?;
        draw_marker_px(&root, MarkerShape::Diamond, super::RED, centre(self.map.target()), r)?;
        let mut keys = vec![(Key::Swatch(OBSTACLE), "obstacle".to_string())];
        if self.free.iter().zip(self.map.obstacles()).any(|(f, o)| !f && !o) {
            keys.push((Key::Swatch(INFLATED), "no room for the robot".into()));
        }
        keys.push((Key::Swatch(heat(0.85)), "pheromone (log scale)".into()));
        keys.push((Key::Line { color: ANT, width: 1, dashed: false }, "the epoch's ants".into()));
        keys.push((Key::Line { color: BEST, width: 3, dashed: false }, "best route so far".into()));
        keys.push((Key::Mark { shape: MarkerShape::Circle, color: super::GREEN }, "start".into()));
        keys.push((Key::Mark { shape: MarkerShape::Diamond, color: super::RED }, "target".into()));
        let x = (size.0 - LEGEND_W + 6) as i32;
        draw_legend(&root, (x, TITLE_H as i32), &keys, 12)?;
        root.present().map_err(draw_err)
    }

    /// Fills the map's pixels: obstacles, the inflation and the heat levels.
    fn paint_cells(&self, rgb: &mut [u8], w: usize, f: &Frame) {
        let (bw, bh) = self.blocks();
        let mut class = vec![None; bw * bh];
        let mw = self.map.width();
        for (i, (&o, &free)) in self.map.obstacles().iter().zip(&self.free).enumerate() {
            let b = (i / mw / self.block) * bw + (i % mw) / self.block;
            if o {
                class[b] = Some(OBSTACLE);
            } else if !free && class[b].is_none() {
                class[b] = Some(INFLATED);
            }
        }
        for by in 0..bh {
            for bx in 0..bw {
                let b = by * bw + bx;
                let level = f.heat[b];
                let c = class[b].unwrap_or_else(|| {
                    if level == u8::MAX { super::FREE } else { heat(f64::from(level) / (HEAT_LEVELS - 1) as f64) }
                });
                for y in by * self.px..(by + 1) * self.px {
                    let row = (y + TITLE_H) * w;
                    for x in bx * self.px..(bx + 1) * self.px {
                        let p = (row + x) * 3;
                        rgb[p..p + 3].copy_from_slice(&[c.0, c.1, c.2]);
                    }
                }
            }
        }
    }
}

/// The ants' routes.
const ANT: RGBColor = RGBColor(20, 70, 200);
/// The best route so far.
const BEST: RGBColor = RGBColor(0, 170, 80);

/// The colours of every frame: the heat levels, the map's and the routes' colours and their blends
/// (the rest of the palette is greys, [`GifPalette::new`]).
fn palette_colours() -> Vec<[u8; 3]> {
    let mut colors: Vec<[u8; 3]> = (0..HEAT_LEVELS)
        .map(|l| {
            let c = heat(l as f64 / (HEAT_LEVELS - 1) as f64);
            [c.0, c.1, c.2]
        })
        .collect();
    let fixed = [WHITE, super::FREE, OBSTACLE, INFLATED, INK, ANT, BEST, super::GREEN, super::RED];
    colors.extend(fixed.iter().map(|c| [c.0, c.1, c.2]));
    // Blends of the routes over the free cells.
    for t in [0.3, 0.55, 0.8] {
        let mix = |a: RGBColor, b: RGBColor| {
            let m = |x: u8, y: u8| (f64::from(x) * t + f64::from(y) * (1.0 - t)).round() as u8;
            [m(a.0, b.0), m(a.1, b.1), m(a.2, b.2)]
        };
        colors.extend([mix(ANT, super::FREE), mix(ANT, heat(0.3)), mix(ANT, heat(0.8)), mix(BEST, super::FREE)]);
    }
    colors
}

/// A fixed GIF palette of 256 entries: an animation's own colours, then greys for the text's
/// anti-aliasing. Shared by the colony's animation and the navigation's (`figures::nav_anim`).
pub(crate) struct GifPalette {
    pub(crate) colors: Vec<[u8; 3]>,
    flat: Vec<u8>,
}

impl GifPalette {
    /// `colors` (at most 256, the rest dropped), then greys from black to white.
    pub(crate) fn new(mut colors: Vec<[u8; 3]>) -> Self {
        colors.truncate(256);
        let used = colors.len();
        while colors.len() < 256 {
            let g = (255 * (colors.len() - used) / (255 - used).max(1)) as u8;
            colors.push([g, g, g]);
        }
        let flat = colors.iter().flatten().copied().collect();
        Self { colors, flat }
    }

    /// The nearest palette entry to `c`, remembered in `cache`.
    pub(crate) fn index(&self, cache: &mut HashMap<[u8; 3], u8>, c: [u8; 3]) -> u8 {
        *cache.entry(c).or_insert_with(|| {
            let d = |p: &[u8; 3]| (0..3).map(|k| (i32::from(p[k]) - i32::from(c[k])).pow(2)).sum::<i32>();
            self.colors.iter().enumerate().min_by_key(|(_, p)| d(p)).map_or(0, |(i, _)| i as u8)
        })
    }
}

/// Encodes `frames` frames of `size` pixels as a looping GIF on `palette`: `draw(rgb, n)` paints
/// frame `n` on a white RGB buffer, `delay_cs(n)` is its delay in hundredths of a second.
///
/// # Errors
/// [`PlotError::Draw`] for a frame too large for a GIF or a failed drawing, [`PlotError::Encode`].
pub(crate) fn encode_gif(
    size: (usize, usize),
    palette: &GifPalette,
    frames: usize,
    delay_cs: impl Fn(usize) -> u16,
    mut draw: impl FnMut(&mut [u8], usize) -> Result<(), PlotError>,
) -> Result<Vec<u8>, PlotError> {
    let (w, h) = size;
    let (Ok(w16), Ok(h16)) = (u16::try_from(w), u16::try_from(h)) else {
        return Err(PlotError::Draw(format!("{w}×{h} pixels are too many for a GIF")));
    };
    let mut bytes = Vec::new();
    {
        let enc_err = |e: gif::EncodingError| PlotError::Encode(format!("GIF: {e}"));
        let mut enc = gif::Encoder::new(&mut bytes, w16, h16, &palette.flat).map_err(enc_err)?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(enc_err)?;
        let mut rgb = vec![255u8; w * h * 3];
        let mut cache = HashMap::new();
        for n in 0..frames {
            rgb.fill(255);
            draw(&mut rgb, n)?;
            let indices: Vec<u8> = rgb.chunks_exact(3).map(|p| palette.index(&mut cache, [p[0], p[1], p[2]])).collect();
            let mut frame = gif::Frame::from_indexed_pixels(w16, h16, indices, None);
            frame.delay = delay_cs(n);
            enc.write_frame(&frame).map_err(enc_err)?;
        }
    }
    Ok(bytes)
}

impl Observer for Recorder {
    fn pheromone(&mut self, _epoch: usize, tau: &[f64]) {
        if tau.len() == self.free.len() {
            self.pending = Some(self.heat_levels(tau));
        }
    }

    fn epoch(&mut self, record: &EpochRecord) -> Control {
        for ant in &record.ants {
            if let (Some(p), Some(c)) = (&ant.path, &ant.cost)
                && self.best.as_ref().is_none_or(|(b, _)| c.cost < *b)
            {
                self.best = Some((c.cost, p.clone()));
            }
        }
        let (bw, bh) = self.blocks();
        // An epoch without a field of its own (the window sends big maps' fields at most 10 times
        // a second) shows the latest one.
        let latest = self.last.as_ref().or(self.frames.last()).map(|f| f.heat.clone());
        let heat = self.pending.take().or(latest).unwrap_or_else(|| vec![u8::MAX; bw * bh]);
        let ants = record.ants.iter().filter_map(|a| a.path.clone()).take(MAX_ANTS_DRAWN).collect();
        let best = self.best.as_ref().map(|b| b.1.clone()).unwrap_or_default();
        let frame = Frame { epoch: record.epoch, heat, ants, best, best_cost: record.best_so_far };
        if record.epoch.is_multiple_of(self.every) {
            self.frames.push(frame);
            self.last = None;
        } else {
            self.last = Some(frame);
        }
        Control::Continue
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spacing_caps_the_frames() {
        let o = AnimOptions { every: 1, max_frames: 11, delay_cs: 10 };
        assert_eq!(o.spacing(10), 1);
        assert_eq!(o.spacing(100), 10);
        assert_eq!(AnimOptions { every: 25, ..o }.spacing(100), 25);
    }

    #[test]
    fn palette_holds_its_own_colours() {
        let p = GifPalette::new(palette_colours());
        assert_eq!(p.colors.len(), 256);
        let mut cache = HashMap::new();
        assert_eq!(p.colors[p.index(&mut cache, [OBSTACLE.0, OBSTACLE.1, OBSTACLE.2]) as usize], [48, 52, 64]);
    }
}
