//! The filter's knowledge of the map: the blocked cells ([`Occupancy`]) and the likelihood field
//! over them ([`Field`], an exact Euclidean distance transform repaired locally when an obstacle
//! is filed), and the log-likelihood of a batch of readings seen from a pose.

use super::super::sim::Pose;
use super::config::FREE_RAMP_CM;
use super::{MAX_FIELD_POINTS, MclError};
use crate::map::{Cell, cell_of_cm};

/// Resolution of the stored field distances, cm.
pub(super) const FIELD_STEP_CM: f64 = 0.01;

/// A squared distance that stands for "no source".
pub(super) const FAR: f64 = 1e30;

/// The grid of cells the filter knows blocked: the map's obstacles and the reported ones.
#[derive(Clone, Debug)]
pub(super) struct Occupancy {
    pub(super) width: usize,
    pub(super) height: usize,
    pub(super) cell_cm: f64,
    pub(super) blocked: Vec<bool>,
}

impl Occupancy {
    pub(super) fn cell_blocked(&self, (x, y): Cell) -> bool {
        x < 0
            || y < 0
            || x as usize >= self.width
            || y as usize >= self.height
            || self.blocked[y as usize * self.width + x as usize]
    }
    pub(super) fn blocked_at(&self, x: f64, y: f64) -> bool {
        self.cell_blocked(cell_of_cm(x, y, self.cell_cm))
    }

    /// How far along the ray from (x, y) in direction (dx, dy) (a unit vector) the first blocked
    /// cell begins, if it begins within `len` cm: 0 when (x, y) itself is blocked. An exact walk
    /// over the cells the ray crosses (Amanatides & Woo 1987); a ray through a corner enters
    /// the cell it lands in next.
    pub(super) fn first_blocked(&self, x: f64, y: f64, dx: f64, dy: f64, len: f64) -> Option<f64> {
        let (mut cx, mut cy) = cell_of_cm(x, y, self.cell_cm);
        if self.cell_blocked((cx, cy)) {
            return Some(0.0);
        }
        let axis = |p: f64, d: f64, c: i32| -> (i32, f64, f64) {
            if d > 0.0 {
                (1, ((f64::from(c) + 1.0) * self.cell_cm - p) / d, self.cell_cm / d)
            } else if d < 0.0 {
                (-1, (f64::from(c) * self.cell_cm - p) / d, -self.cell_cm / d)
            } else {
                (0, f64::INFINITY, f64::INFINITY)
            }
        };
        let (sx, mut tx, dtx) = axis(x, dx, cx);
        let (sy, mut ty, dty) = axis(y, dy, cy);
        loop {
            let t = tx.min(ty);
            if t > len {
                return None;
            }
            if tx <= ty {
                cx += sx;
                tx += dtx;
            } else {
                cy += sy;
                ty += dty;
            }
            if self.cell_blocked((cx, cy)) {
                return Some(t.max(0.0));
            }
        }
    }
}

/// The likelihood field: the distance to the nearest obstacle boundary on a grid `k` times finer
/// than the map's, with `pad` points of obstacle around the map, capped at `cap` cm; stored in
/// units of [`FIELD_STEP_CM`].
#[derive(Clone, Debug)]
pub(super) struct Field {
    pub(super) k: usize,
    pub(super) h: f64,
    pub(super) pad: usize,
    pub(super) w: usize,
    pub(super) hgt: usize,
    pub(super) cap: f64,
    pub(super) dist: Vec<u16>,
}

/// A window of field points, `[x0, x1) × [y0, y1)`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Rect {
    pub(super) x0: usize,
    pub(super) y0: usize,
    pub(super) x1: usize,
    pub(super) y1: usize,
}

impl Field {
    pub(super) fn new(occ: &Occupancy, resolution_cm: f64, cap: f64) -> Result<Self, MclError> {
        let k = (occ.cell_cm / resolution_cm).ceil().clamp(1.0, 64.0) as usize;
        let h = occ.cell_cm / k as f64;
        let pad = (cap / h).ceil() as usize + 2;
        let (w, hgt) = (occ.width * k + 2 * pad, occ.height * k + 2 * pad);
        let points = w.saturating_mul(hgt);
        if points > MAX_FIELD_POINTS {
            return Err(MclError::FieldTooLarge { points });
        }
        let mut f = Self { k, h, pad, w, hgt, cap, dist: vec![0; points] };
        let all = Rect { x0: 0, y0: 0, x1: w, y1: hgt };
        f.recompute(occ, all, all);
        Ok(f)
    }

    /// True when field point (i, j) lies in a blocked cell (the padding is blocked).
    pub(super) fn point_blocked(&self, occ: &Occupancy, i: usize, j: usize) -> bool {
        let cell = |a: usize| (a as i64 - self.pad as i64).div_euclid(self.k as i64) as i32;
        occ.cell_blocked((cell(i), cell(j)))
    }

    /// Recomputes the field inside `inner` from the sources inside `outer` (which must hold every
    /// point within `cap` of `inner`).
    pub(super) fn recompute(&mut self, occ: &Occupancy, outer: Rect, inner: Rect) {
        let (ww, wh) = (outer.x1 - outer.x0, outer.y1 - outer.y0);
        let mut to_obstacle = vec![FAR; ww * wh];
        let mut to_free = vec![FAR; ww * wh];
        let mut blocked = vec![false; ww * wh];
        for b in 0..wh {
            for a in 0..ww {
                let i = b * ww + a;
                blocked[i] = self.point_blocked(occ, outer.x0 + a, outer.y0 + b);
                if blocked[i] { to_obstacle[i] = 0.0 } else { to_free[i] = 0.0 }
            }
        }
        edt_2d(&mut to_obstacle, ww, wh);
        edt_2d(&mut to_free, ww, wh);
        for j in inner.y0..inner.y1 {
            for i in inner.x0..inner.x1 {
                let o = (j - outer.y0) * ww + (i - outer.x0);
                let d2 = if blocked[o] { to_free[o] } else { to_obstacle[o] };
                // From the point's centre to the boundary: half a point short of the nearest
                // other-side point's centre.
                let d = ((d2.sqrt() - 0.5) * self.h).clamp(0.0, self.cap);
                self.dist[j * self.w + i] = (d / FIELD_STEP_CM).round() as u16;
            }
        }
    }

    /// The stored distance at (x, y) cm, in units of [`FIELD_STEP_CM`]; the cap beyond the field.
    #[inline]
    pub(super) fn at(&self, x: f64, y: f64) -> u16 {
        let i = (x / self.h).floor() + self.pad as f64;
        let j = (y / self.h).floor() + self.pad as f64;
        if i >= 0.0 && j >= 0.0 && (i as usize) < self.w && (j as usize) < self.hgt {
            self.dist[j as usize * self.w + i as usize]
        } else {
            (self.cap / FIELD_STEP_CM).round() as u16
        }
    }

    /// Repairs the field around cell `c` after it became blocked.
    pub(super) fn block(&mut self, occ: &Occupancy, c: Cell) {
        let reach = (self.cap / self.h).ceil() as i64 + 1;
        let (k, pad) = (self.k as i64, self.pad as i64);
        let clip = |v: i64, hi: usize| v.clamp(0, hi as i64) as usize;
        let (x0, y0) = (i64::from(c.0) * k + pad, i64::from(c.1) * k + pad);
        let (x1, y1) = (x0 + k, y0 + k);
        let inner = Rect {
            x0: clip(x0 - reach, self.w),
            y0: clip(y0 - reach, self.hgt),
            x1: clip(x1 + reach, self.w),
            y1: clip(y1 + reach, self.hgt),
        };
        let outer = Rect {
            x0: clip(x0 - 2 * reach, self.w),
            y0: clip(y0 - 2 * reach, self.hgt),
            x1: clip(x1 + 2 * reach, self.w),
            y1: clip(y1 + 2 * reach, self.hgt),
        };
        self.recompute(occ, outer, inner);
    }
}

/// Squared Euclidean distance transform of a row-major `w × h` grid in place (0 at a source,
/// [`FAR`] elsewhere), in grid units: columns, then rows.
pub(super) fn edt_2d(g: &mut [f64], w: usize, h: usize) {
    let n = w.max(h);
    let (mut f, mut d) = (vec![0.0; n], vec![0.0; n]);
    let (mut v, mut z) = (Vec::with_capacity(n), Vec::with_capacity(n + 1));
    for x in 0..w {
        for y in 0..h {
            f[y] = g[y * w + x];
        }
        edt_1d(&f[..h], &mut d[..h], &mut v, &mut z);
        for y in 0..h {
            g[y * w + x] = d[y];
        }
    }
    for y in 0..h {
        f[..w].copy_from_slice(&g[y * w..(y + 1) * w]);
        edt_1d(&f[..w], &mut d[..w], &mut v, &mut z);
        g[y * w..(y + 1) * w].copy_from_slice(&d[..w]);
    }
}

/// The lower envelope of the parabolas `(q − p)² + f(p)` over the points `p` with a finite `f`
/// (Felzenszwalb & Huttenlocher 2012), evaluated at every `q`.
pub(super) fn edt_1d(f: &[f64], d: &mut [f64], v: &mut Vec<usize>, z: &mut Vec<f64>) {
    v.clear();
    z.clear();
    let meet = |p: usize, q: usize| {
        let (pf, qf) = (p as f64, q as f64);
        ((f[q] + qf * qf) - (f[p] + pf * pf)) / (2.0 * (qf - pf))
    };
    for q in (0..f.len()).filter(|&q| f[q] < FAR) {
        // Drop the parabolas the new one hides; the first one's region starts at −∞, so it is
        // never dropped (a finite meeting point lies right of it).
        let mut s = f64::NEG_INFINITY;
        while let (Some(&p), Some(&zl)) = (v.last(), z.last()) {
            s = meet(p, q);
            if s > zl {
                break;
            }
            v.pop();
            z.pop();
            s = f64::NEG_INFINITY;
        }
        v.push(q);
        z.push(s);
    }
    if v.is_empty() {
        d.fill(FAR);
        return;
    }
    let mut k = 0;
    for (q, out) in d.iter_mut().enumerate() {
        while k + 1 < v.len() && z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        *out = (q as f64 - p as f64).powi(2) + f[p];
    }
}

/// The log-likelihood of free stretches (`free`: robot-frame unit directions and lengths, cm)
/// seen from `pose`: `log_miss` (`ln(free_miss)`) for each stretch the map blocks at least
/// [`FREE_RAMP_CM`] before its end, proportionally less for one blocked closer to its end.
#[inline]
pub(super) fn free_log_likelihood(occ: &Occupancy, log_miss: f64, pose: Pose, free: &[(f64, f64, f64)]) -> f64 {
    if free.is_empty() {
        return 0.0;
    }
    let (s, c) = pose.theta.sin_cos();
    free.iter()
        .filter_map(|&(ux, uy, len)| {
            occ.first_blocked(pose.x, pose.y, c * ux - s * uy, s * ux + c * uy, len).map(|t| len - t)
        })
        .map(|inside| log_miss * (inside / FREE_RAMP_CM).min(1.0))
        .sum()
}

/// The log-likelihood of a batch of readings (`local`, robot frame, cm) seen from `pose`: the
/// sum of the table's values at the field distances of their end points.
#[inline]
pub(super) fn log_likelihood(field: &Field, table: &[f64], pose: Pose, local: &[(f64, f64)]) -> f64 {
    let (s, c) = pose.theta.sin_cos();
    local.iter().map(|&(rx, ry)| table[usize::from(field.at(pose.x + c * rx - s * ry, pose.y + s * rx + c * ry))]).sum()
}
