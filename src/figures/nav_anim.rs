//! A Mode II navigation as an animated GIF: one frame per event of interest (a route planned or
//! replanned, a waypoint reached, an obstacle reported or forgotten, the end) with the map, the
//! obstacles the planner knows (those the robot reported appearing as it reports them), the
//! simulated world's obstacles not reported yet (faintly, when the world is known), the robot's
//! true path (when the simulator gives it) and its estimated path so far, the current route, the
//! start and target, a legend, the frame number and the time.
//!
//! [`NavRecorder`] is fed the navigator's events ([`NavRecorder::event`]) and keeps only what the
//! frames need; [`NavRecorder::gif`] draws them (a map larger than [`MAX_MAP_PX`] cells a side is
//! pooled into blocks of cells, one pixel each) and encodes them with the `gif` crate on a fixed
//! palette. Nothing here touches a file.

use plotters::prelude::*;

use crate::map::{CSpace, Cell, GridMap};
use crate::plot::anim::{AnimOptions, GifPalette, MAX_CELL_PX, MAX_MAP_PX, encode_gif};
use crate::plot::draw_marker_px;
use crate::plot::{Area, FONT, INFLATED, INK, Key, MarkerShape, OBSTACLE, PlotError, draw_err, draw_legend};
use crate::robot::events::{NavEvent, count};
use crate::robot::protocol::RobotState;

/// The most frames of a navigation's animation by default ([`AnimOptions::max_frames`]).
pub const DEFAULT_MAX_FRAMES: usize = 150;
/// Width of the legend column in pixels.
pub const LEGEND_W: usize = 200;
/// Height of the title strip in pixels.
pub const TITLE_H: usize = 26;
/// The least height of a frame (room for the legend), pixels.
const MIN_H: usize = TITLE_H + 200;

/// Obstacles the robot reported.
const REPORTED: RGBColor = RGBColor(240, 120, 0);
/// The world's obstacles the robot has not reported yet.
const HIDDEN: RGBColor = RGBColor(214, 208, 222);
/// The current route.
const ROUTE: RGBColor = RGBColor(0, 150, 60);
/// The estimated path (the robot's pose reports).
const EST: RGBColor = RGBColor(20, 70, 200);
/// The true path (the simulator's).
const TRUTH: RGBColor = RGBColor(150, 40, 160);

/// How a navigation's animation is recorded: [`AnimOptions`], its `every` counted in events of
/// interest (poses, plans, obstacles) and the end always framed; by default
/// [`default_options`].
pub type NavAnimOptions = AnimOptions;

/// The navigation's default options: every event of interest, at most [`DEFAULT_MAX_FRAMES`]
/// frames, a quarter of a second apart.
pub fn default_options() -> NavAnimOptions {
    AnimOptions { every: 1, max_frames: DEFAULT_MAX_FRAMES, delay_cs: 25 }
}

/// One recorded moment: lengths of the recorder's logs at that time.
#[derive(Clone, Debug)]
struct Frame {
    t_s: f64,
    what: String,
    /// Entries of the obstacle log applied.
    changes: usize,
    /// The current route (an index into the routes), if one was planned.
    route: Option<usize>,
    est: usize,
    truth: usize,
    replans: usize,
}

/// Records a navigation for [`NavRecorder::gif`].
#[derive(Debug)]
pub struct NavRecorder {
    map: GridMap,
    /// Cells without room for the robot on the map at the start (not obstacles themselves).
    inflated: Vec<bool>,
    /// The simulated world's obstacles, when known.
    world: Option<Vec<bool>>,
    opts: NavAnimOptions,
    /// The current spacing of frames in events of interest (doubles when frames are thinned).
    every: usize,
    /// Cells per block side (1 unless the map is larger than [`MAX_MAP_PX`]).
    block: usize,
    /// Pixels per block side.
    px: usize,
    /// Obstacles reported (`true`) and forgotten again (`false`), in order.
    changes: Vec<(Cell, bool)>,
    routes: Vec<Vec<Cell>>,
    est: Vec<[f64; 2]>,
    truth: Vec<[f64; 2]>,
    interesting: usize,
    replans: usize,
    frames: Vec<Frame>,
    finished: bool,
    /// Whether pose reports are recorded: from the first one of a robot on its way (not idle)
    /// on, until the robot resets.
    tracking: bool,
}

impl NavRecorder {
    /// A recorder for a navigation on the planner's map `map` (as it is at the start); `world` is
    /// the simulated robot's world when there is one (same size as `map`).
    #[must_use]
    pub fn new(map: &GridMap, world: Option<&GridMap>, opts: &NavAnimOptions) -> Self {
        let side = map.width().max(map.height()).max(1);
        let block = side.div_ceil(MAX_MAP_PX);
        let px = if block > 1 { 1 } else { (MAX_MAP_PX / side).clamp(1, MAX_CELL_PX) };
        let cs = CSpace::new(map);
        let inflated = cs.free_mask().iter().zip(map.obstacles()).map(|(&f, &o)| !f && !o).collect();
        let world =
            world.filter(|w| (w.width(), w.height()) == (map.width(), map.height())).map(|w| w.obstacles().to_vec());
        Self {
            map: map.clone(),
            inflated,
            world,
            opts: NavAnimOptions { every: opts.every.max(1), max_frames: opts.max_frames.max(2), ..*opts },
            every: opts.every.max(1),
            block,
            px,
            changes: Vec::new(),
            routes: Vec::new(),
            est: Vec::new(),
            truth: Vec::new(),
            interesting: 0,
            replans: 0,
            frames: Vec::new(),
            finished: false,
            tracking: false,
        }
    }

    /// The size of every frame in pixels: the (pooled) map beside the legend, below the title.
    #[must_use]
    pub fn size(&self) -> (usize, usize) {
        let (bw, bh) = self.blocks();
        (bw * self.px + LEGEND_W, (bh * self.px + TITLE_H).max(MIN_H))
    }

    /// How many frames [`NavRecorder::gif`] draws.
    #[must_use]
    pub fn frame_count(&self) -> usize {
        self.frames.len()
    }

    /// The blocks across and down.
    fn blocks(&self) -> (usize, usize) {
        (self.map.width().div_ceil(self.block), self.map.height().div_ceil(self.block))
    }

    /// Takes in event `e` of the navigation, `t_s` seconds after its start; `truth_cm` is where the
    /// simulated robot truly stands (when known), sampled with each pose report.
    pub fn event(&mut self, t_s: f64, e: &NavEvent, truth_cm: Option<[f64; 2]>) {
        if self.finished {
            return;
        }
        let what = match e {
            NavEvent::Pose { x_cm, y_cm, state, .. } => {
                // A robot not told its pose yet (idle at power-up, after a reset) reports the
                // origin: the paths start once it moves.
                self.tracking |= *state != RobotState::Idle;
                if self.tracking {
                    self.est.push([*x_cm, *y_cm]);
                    self.truth.extend(truth_cm);
                }
                return;
            }
            NavEvent::PoseCorrected { to, .. } => {
                self.est.push([to[0], to[1]]);
                return;
            }
            NavEvent::RobotReset => {
                self.tracking = false;
                return;
            }
            NavEvent::Planned { route, cells, replan, .. } => {
                self.routes.push(cells.clone());
                self.replans += usize::from(*replan);
                format!("{} route {route}", if *replan { "replanned" } else { "planned" })
            }
            NavEvent::Reached { index } => format!("waypoint {index} reached"),
            NavEvent::Obstacle { cell, new: true } => {
                self.changes.push((*cell, true));
                format!("obstacle reported at ({}, {})", cell.0, cell.1)
            }
            NavEvent::Forgotten { cells } => {
                self.changes.extend(cells.iter().map(|&c| (c, false)));
                format!("{} forgotten", count(cells.len(), "reported obstacle"))
            }
            NavEvent::Finished { outcome } => {
                self.finished = true;
                self.push(t_s, outcome.to_string());
                return;
            }
            _ => return,
        };
        self.interesting += 1;
        if (self.interesting - 1).is_multiple_of(self.every) {
            self.push(t_s, what);
        }
    }

    /// Keeps a frame of the present; thins the frames (every other one, the spacing doubled) when
    /// there are more than the options allow.
    fn push(&mut self, t_s: f64, what: String) {
        let frame = Frame {
            t_s,
            what,
            changes: self.changes.len(),
            route: self.routes.len().checked_sub(1),
            est: self.est.len(),
            truth: self.truth.len(),
            replans: self.replans,
        };
        self.frames.push(frame);
        // One place is kept for the last frame.
        let cap = if self.finished { self.opts.max_frames } else { self.opts.max_frames - 1 };
        while self.frames.len() > cap {
            let last = self.finished.then(|| self.frames.pop()).flatten();
            let mut n = 0;
            self.frames.retain(|_| {
                n += 1;
                n % 2 == 1
            });
            self.every *= 2;
            self.frames.extend(last);
        }
    }

    /// The obstacles known to the planner at frame `f` (the map's and the reported ones).
    fn known(&self, f: &Frame) -> Vec<bool> {
        let mut known = self.map.obstacles().to_vec();
        for &(c, on) in &self.changes[..f.changes] {
            if self.map.contains(c) {
                known[self.map.index(c)] = on || self.map.is_obstacle(c);
            }
        }
        known
    }

    /// The frames drawn and encoded as an animated GIF (looping; the last frame held 3 s).
    ///
    /// # Errors
    /// [`PlotError::Empty`] when no frame was recorded, [`PlotError::Draw`] or
    /// [`PlotError::Encode`] when drawing or encoding fails.
    pub fn gif(&self) -> Result<Vec<u8>, PlotError> {
        if self.frames.is_empty() {
            return Err(PlotError::Empty("no navigation event was recorded".into()));
        }
        crate::plot::ensure_font()?;
        let (w, h) = self.size();
        let palette = GifPalette::new(palette_colours());
        let count = self.frames.len();
        let delay = |n: usize| if n + 1 == count { 300 } else { self.opts.delay_cs.max(1) };
        encode_gif((w, h), &palette, count, delay, |rgb, n| self.draw_frame(rgb, (w, h), &self.frames[n], (n, count)))
    }

    /// A point in cm of the map frame as a pixel of the frame.
    fn cm_px(&self, p: [f64; 2]) -> (i32, i32) {
        let k = self.px as f64 / (self.map.cell_size_cm() * self.block as f64);
        ((p[0] * k).round() as i32, (p[1] * k).round() as i32 + TITLE_H as i32)
    }

    /// A cell's (its block's) centre as a pixel of the frame.
    fn cell_px(&self, c: Cell) -> (i32, i32) {
        let p = |v: i32| ((v.max(0) as usize / self.block) * self.px) as i32 + (self.px as i32) / 2;
        (p(c.0), p(c.1) + TITLE_H as i32)
    }

    /// Draws frame `f` (the `nth.0`-th of `nth.1`) on the RGB buffer `rgb` of `size` pixels.
    fn draw_frame(
        &self,
        rgb: &mut [u8],
        size: (usize, usize),
        f: &Frame,
        nth: (usize, usize),
    ) -> Result<(), PlotError> {
        let known = self.known(f);
        let hidden = self.paint_cells(rgb, size.0, &known);
        let root: Area<'_> = BitMapBackend::with_buffer(rgb, (size.0 as u32, size.1 as u32)).into_drawing_area();
        let font = (FONT, 15).into_font().color(&INK);
        let title = format!(
            "{}: {:.1} s, frame {} of {}, {}: {}",
            self.map.name(),
            f.t_s,
            nth.0 + 1,
            nth.1,
            count(f.replans, "replan"),
            f.what
        );
        root.draw(&Text::new(title, (6, 5), font)).map_err(draw_err)?;
        let wide = if self.px >= 4 { 3 } else { 2 };
        if let Some(r) = f.route.map(|i| &self.routes[i]) {
            let pts: Vec<_> = r.iter().map(|&c| self.cell_px(c)).collect();
            root.draw(&PathElement::new(pts, ROUTE.stroke_width(wide))).map_err(draw_err)?;
        }
        let truth: Vec<_> = self.truth[..f.truth].iter().map(|&p| self.cm_px(p)).collect();
        root.draw(&PathElement::new(truth, TRUTH.stroke_width(wide))).map_err(draw_err)?;
        let est: Vec<_> = self.est[..f.est].iter().map(|&p| self.cm_px(p)).collect();
        let here = est.last().copied();
        root.draw(&PathElement::new(est, EST.stroke_width(1))).map_err(draw_err)?;
        let r = (self.px as i32 / 2 + 2).clamp(4, 7);
        draw_marker_px(&root, MarkerShape::Circle, crate::plot::GREEN, self.cell_px(self.map.start()), r)?;
        draw_marker_px(&root, MarkerShape::Diamond, crate::plot::RED, self.cell_px(self.map.target()), r)?;
        if let Some(p) = here {
            draw_marker_px(&root, MarkerShape::Square, EST, p, r)?;
        }
        let mut keys = vec![(Key::Swatch(OBSTACLE), "obstacle (map)".to_string())];
        keys.push((Key::Swatch(REPORTED), "obstacle reported".into()));
        if hidden {
            keys.push((Key::Swatch(HIDDEN), "not reported yet (world)".into()));
        }
        if self.inflated.iter().any(|&i| i) {
            keys.push((Key::Swatch(INFLATED), "no room for the robot".into()));
        }
        keys.push((Key::Line { color: ROUTE, width: 3, dashed: false }, "current route".into()));
        if !self.truth.is_empty() {
            keys.push((Key::Line { color: TRUTH, width: 3, dashed: false }, "true path".into()));
        }
        keys.push((Key::Line { color: EST, width: 1, dashed: false }, "estimated path".into()));
        keys.push((Key::Mark { shape: MarkerShape::Square, color: EST }, "the robot (estimate)".into()));
        keys.push((Key::Mark { shape: MarkerShape::Circle, color: crate::plot::GREEN }, "start".into()));
        keys.push((Key::Mark { shape: MarkerShape::Diamond, color: crate::plot::RED }, "target".into()));
        let x = (size.0 - LEGEND_W + 6) as i32;
        draw_legend(&root, (x, TITLE_H as i32), &keys, 12)?;
        root.present().map_err(draw_err)
    }

    /// Fills the map's pixels (a block takes the first of: an obstacle of the map, a reported
    /// one, a world obstacle not reported yet, no room for the robot, free). Returns whether any
    /// world obstacle was not reported yet.
    fn paint_cells(&self, rgb: &mut [u8], w: usize, known: &[bool]) -> bool {
        let (bw, bh) = self.blocks();
        let mw = self.map.width();
        let base = self.map.obstacles();
        // 0 free, 1 no room, 2 hidden, 3 reported, 4 obstacle.
        let mut class = vec![0u8; bw * bh];
        let mut any_hidden = false;
        for i in 0..known.len() {
            let c = if base[i] {
                4
            } else if known[i] {
                3
            } else if self.world.as_ref().is_some_and(|wo| wo[i]) {
                any_hidden = true;
                2
            } else {
                u8::from(self.inflated[i])
            };
            let b = (i / mw / self.block) * bw + (i % mw) / self.block;
            class[b] = class[b].max(c);
        }
        let colours = [crate::plot::FREE, INFLATED, HIDDEN, REPORTED, OBSTACLE];
        for by in 0..bh {
            for bx in 0..bw {
                let c = colours[usize::from(class[by * bw + bx])];
                for y in by * self.px..(by + 1) * self.px {
                    let row = (y + TITLE_H) * w;
                    for x in bx * self.px..(bx + 1) * self.px {
                        let p = (row + x) * 3;
                        rgb[p..p + 3].copy_from_slice(&[c.0, c.1, c.2]);
                    }
                }
            }
        }
        any_hidden
    }
}

/// The colours of every frame: the map's and the paths' colours and their blends over the free
/// cells (the rest of the palette is greys, [`GifPalette::new`]).
fn palette_colours() -> Vec<[u8; 3]> {
    let fixed = [
        WHITE,
        crate::plot::FREE,
        OBSTACLE,
        INFLATED,
        INK,
        REPORTED,
        HIDDEN,
        ROUTE,
        EST,
        TRUTH,
        crate::plot::GREEN,
        crate::plot::RED,
    ];
    let mut colors: Vec<[u8; 3]> = fixed.iter().map(|c| [c.0, c.1, c.2]).collect();
    for t in [0.25, 0.5, 0.75] {
        let mix = |a: RGBColor, b: RGBColor| {
            let m = |x: u8, y: u8| (f64::from(x) * t + f64::from(y) * (1.0 - t)).round() as u8;
            [m(a.0, b.0), m(a.1, b.1), m(a.2, b.2)]
        };
        for line in [ROUTE, EST, TRUTH, crate::plot::GREEN, crate::plot::RED, INK] {
            colors.extend([mix(line, crate::plot::FREE), mix(line, WHITE), mix(line, INFLATED), mix(line, HIDDEN)]);
        }
    }
    colors
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;
    use crate::robot::events::Outcome;

    fn pose(x: f64, y: f64) -> NavEvent {
        NavEvent::Pose { x_cm: x, y_cm: y, heading_deg: 0.0, state: RobotState::Following }
    }

    fn planned(replan: bool, cells: Vec<Cell>) -> NavEvent {
        NavEvent::Planned { route: u8::from(replan), cells, waypoints: vec![], length: 1.0, replan }
    }

    /// A short navigation: a plan, poses, waypoints, an obstacle, a replan, the end.
    fn record(map: &GridMap, world: Option<&GridMap>, opts: &NavAnimOptions, reached: usize) -> NavRecorder {
        let mut r = NavRecorder::new(map, world, opts);
        let idle = NavEvent::Pose { x_cm: 0.0, y_cm: 0.0, heading_deg: 0.0, state: RobotState::Idle };
        r.event(0.0, &idle, Some([6.0, 6.0]));
        r.event(0.0, &planned(false, vec![(1, 1), (5, 1), (8, 8)]), None);
        for i in 0..reached {
            let x = 4.0 + i as f64;
            r.event(0.1 * i as f64, &pose(x, x), Some([x + 1.0, x]));
            r.event(0.1 * i as f64, &NavEvent::Reached { index: i as u16 }, None);
        }
        r.event(1.0, &NavEvent::Obstacle { cell: (5, 5), new: true }, None);
        r.event(1.1, &planned(true, vec![(2, 2), (8, 8)]), None);
        r.event(2.0, &NavEvent::Finished { outcome: Outcome::Reached }, None);
        r
    }

    fn decode(bytes: &[u8]) -> (u16, u16, usize) {
        let mut opts = gif::DecodeOptions::new();
        opts.set_color_output(gif::ColorOutput::Indexed);
        let mut d = opts.read_info(bytes).expect("a GIF header");
        let (w, h) = (d.width(), d.height());
        let mut n = 0;
        while d.read_next_frame().expect("a frame decodes").is_some() {
            n += 1;
        }
        (w, h, n)
    }

    fn small_map() -> GridMap {
        let mut m = GridMap::new(10, 10).expect("a map");
        m.set_start((1, 1));
        m.set_target((8, 8));
        m
    }

    #[test]
    fn a_frame_per_event_of_interest_and_the_end() {
        let map = small_map();
        let r = record(&map, None, &default_options(), 3);
        // The plan, 3 waypoints, the obstacle, the replan, the end.
        assert_eq!(r.frame_count(), 7);
        let bytes = r.gif().expect("a GIF");
        let (w, h, n) = decode(&bytes);
        assert_eq!(n, 7);
        assert_eq!((usize::from(w), usize::from(h)), r.size());
        // 10 cells at 12 px beside the legend.
        assert_eq!(r.size(), (120 + LEGEND_W, MIN_H));
        // The idle robot's first pose (the origin, before it is told its pose) is left out.
        assert_eq!((r.est.len(), r.truth.len()), (3, 3));
        assert_eq!(r.est[0], [4.0, 4.0]);
        let every2 = record(&map, None, &NavAnimOptions { every: 2, ..default_options() }, 3);
        // Events of interest 1, 3, 5 of 6, and the end.
        assert_eq!(every2.frame_count(), 4);
    }

    #[test]
    fn frames_are_capped_and_the_end_kept() {
        let map = small_map();
        let opts = NavAnimOptions { max_frames: 10, ..default_options() };
        let r = record(&map, None, &opts, 100);
        assert!((5..=10).contains(&r.frame_count()), "{} frames", r.frame_count());
        assert_eq!(r.frames.last().map(|f| f.what.as_str()), Some("the robot reached the target"));
        assert_eq!(r.frames[0].what, "planned route 0");
        assert_eq!(decode(&r.gif().expect("a GIF")).2, r.frame_count());
    }

    #[test]
    fn reported_and_hidden_obstacles_are_painted() {
        let map = small_map();
        let mut world = map.clone();
        world.set_obstacle((5, 5), true);
        world.set_obstacle((6, 2), true);
        let r = record(&map, Some(&world), &default_options(), 1);
        let (w, h) = r.size();
        let pixel = |rgb: &[u8], c: Cell| {
            let (x, y) = (c.0 as usize * r.px + r.px / 2, c.1 as usize * r.px + 1 + TITLE_H);
            let p = (y * w + x) * 3;
            [rgb[p], rgb[p + 1], rgb[p + 2]]
        };
        let first = &r.frames[0];
        let mut rgb = vec![255u8; w * h * 3];
        assert!(r.paint_cells(&mut rgb, w, &r.known(first)));
        assert_eq!(pixel(&rgb, (5, 5)), [HIDDEN.0, HIDDEN.1, HIDDEN.2]);
        let last = r.frames.last().expect("frames");
        assert!(r.paint_cells(&mut rgb, w, &r.known(last)));
        assert_eq!(pixel(&rgb, (5, 5)), [REPORTED.0, REPORTED.1, REPORTED.2]);
        assert_eq!(pixel(&rgb, (6, 2)), [HIDDEN.0, HIDDEN.1, HIDDEN.2]);
        assert_eq!(pixel(&rgb, (0, 0)), [crate::plot::FREE.0, crate::plot::FREE.1, crate::plot::FREE.2]);
    }

    #[test]
    fn a_large_map_is_pooled_to_512_pixels() {
        let mut map = GridMap::new(1030, 700).expect("a map");
        map.set_start((1, 1));
        map.set_target((1000, 600));
        let r = NavRecorder::new(&map, None, &default_options());
        assert_eq!(r.block, 3);
        assert_eq!(r.size(), (344 + LEGEND_W, 234 + TITLE_H));
    }

    #[test]
    fn nothing_recorded_is_an_error() {
        let r = NavRecorder::new(&small_map(), None, &default_options());
        assert!(matches!(r.gif(), Err(PlotError::Empty(_))));
    }

    #[test]
    fn palette_holds_its_own_colours() {
        let p = GifPalette::new(palette_colours());
        assert_eq!(p.colors.len(), 256);
        let mut cache = HashMap::new();
        assert_eq!(p.colors[p.index(&mut cache, [REPORTED.0, REPORTED.1, REPORTED.2]) as usize], [240, 120, 0]);
    }
}
