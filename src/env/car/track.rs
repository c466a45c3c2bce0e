//! The MPOPIS race track (`curve.csv`, 946 centre-line points, closed, 1186.6 m, lane
//! half-width 15 m) with exact and reference ("coarse") distance-to-centre queries.
//!
//! Exact queries use a uniform grid: every cell stores the segments that can be nearest to any
//! point in the cell, so a query scans a handful of segments. Points outside the grid use a
//! branch-and-bound scan over chunks of segments. Both return exactly the brute-force minimum.

use crate::lanes::Lane;
use std::sync::OnceLock;

/// The centre line, embedded so the browser build needs no file access (MIT, sisl/MPOPIS).
const CURVE_CSV: &str = include_str!("../../../data/mpopis-track-curve.csv");

/// Lane half-width w (m): the car is inside the track iff d < w.
pub const HALF_WIDTH: f64 = 15.0;

/// Every `COARSE_STRIDE`-th centre-line point forms the reference's coarse centre line.
const COARSE_STRIDE: usize = 20;
/// Grid cell edge (m).
const CELL: f64 = 2.0;
/// How many times a cell is quartered when its candidate list is narrowed (see `Track::refine`).
const SPLITS: usize = 2;
/// Cells whose centre is farther than this (m) from the centre line are not narrowed.
const REFINE_WITHIN: f64 = HALF_WIDTH + 5.0;
/// Cells per block edge in the two-level grid build.
const BLOCK: usize = 4;
/// How far (m) the grid extends beyond the track's bounding box.
const GRID_MARGIN: f64 = 80.0;
/// Segments per chunk in the fallback branch-and-bound scan.
const CHUNK: usize = 16;

/// How the distance from the centre line is measured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DistanceMode {
    /// Exact Euclidean distance to the dense closed polyline (default).
    #[default]
    Exact,
    /// The reference implementation's approximation: nearest of 48 sub-sampled points, then the
    /// distance to the infinite line through it and its nearer neighbour (mpopis-facts.md §4.2).
    Coarse,
}

/// Result of an exact nearest-point query on the centre line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    /// Euclidean distance (m) from the query point to the closed centre line.
    pub distance: f64,
    /// Arc length (m) of the nearest centre-line point, in [0, length).
    pub progress: f64,
    /// Index i of the nearest segment (from point i to point i+1, the last one closing the loop).
    pub segment: usize,
}

/// One centre-line segment, prepared for point–segment distance.
#[derive(Clone, Copy, Debug)]
struct Segment {
    ax: f64,
    ay: f64,
    dx: f64,
    dy: f64,
    /// 1/|d|² (0 for a degenerate segment).
    inv_len2: f64,
    /// Arc length at the segment start.
    s0: f64,
    len: f64,
}

impl Segment {
    /// Squared distance from (x, y) to the segment and the clamped parameter t ∈ [0, 1].
    #[inline(always)]
    fn dist2(&self, x: f64, y: f64) -> (f64, f64) {
        let wx = x - self.ax;
        let wy = y - self.ay;
        let t = ((wx * self.dx + wy * self.dy) * self.inv_len2).clamp(0.0, 1.0);
        let ex = wx - t * self.dx;
        let ey = wy - t * self.dy;
        (ex * ex + ey * ey, t)
    }
}

/// The closed race track: centre line, boundaries and distance/progress queries.
#[derive(Clone, Debug)]
pub struct Track {
    centre: Vec<[f64; 2]>,
    left: Vec<[f64; 2]>,
    right: Vec<[f64; 2]>,
    segments: Vec<Segment>,
    length: f64,
    coarse: Vec<[f64; 2]>,
    // Uniform grid of candidate segments.
    gx0: f64,
    gy0: f64,
    nx: usize,
    ny: usize,
    cell_start: Vec<u32>,
    cell_segs: Vec<u16>,
    // Fallback: bounding circles (cx, cy, radius) of consecutive segment chunks.
    chunks: Vec<[f64; 3]>,
}

impl Track {
    /// The MPOPIS track, built once per process and shared by every environment.
    pub fn shared() -> &'static Track {
        static TRACK: OnceLock<Track> = OnceLock::new();
        TRACK.get_or_init(Track::new)
    }

    /// Parses the embedded centre line and builds boundaries and the query grid (a few ms).
    /// Prefer [`Track::shared`].
    pub fn new() -> Track {
        let centre: Vec<[f64; 2]> = CURVE_CSV
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .map(|l| {
                let mut it = l.split(',').map(|v| v.trim().parse::<f64>().expect("track CSV number"));
                [it.next().expect("x"), it.next().expect("y")]
            })
            .collect();
        Track::from_points(centre)
    }

    /// Builds a closed track from centre-line points (the loop closes from the last to the first).
    fn from_points(centre: Vec<[f64; 2]>) -> Track {
        let n = centre.len();
        assert!(n >= 3 && n <= u16::MAX as usize, "track needs 3..=65535 points");

        // Boundaries: centre ± w·n̂ with central-difference normals (one-sided at the ends).
        let mut left = Vec::with_capacity(n);
        let mut right = Vec::with_capacity(n);
        for i in 0..n {
            let (p, q) = if i == 0 {
                (centre[0], centre[1])
            } else if i == n - 1 {
                (centre[n - 2], centre[n - 1])
            } else {
                (centre[i - 1], centre[i + 1])
            };
            let (tx, ty) = (q[0] - p[0], q[1] - p[1]);
            let norm = (tx * tx + ty * ty).sqrt();
            let (nx, ny) = (-ty / norm, tx / norm);
            let c = centre[i];
            left.push([c[0] + HALF_WIDTH * nx, c[1] + HALF_WIDTH * ny]);
            right.push([c[0] - HALF_WIDTH * nx, c[1] - HALF_WIDTH * ny]);
        }

        let mut segments = Vec::with_capacity(n);
        let mut s0 = 0.0;
        for i in 0..n {
            let a = centre[i];
            let b = centre[(i + 1) % n];
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len2 = dx * dx + dy * dy;
            let len = len2.sqrt();
            let inv_len2 = if len2 > 0.0 { 1.0 / len2 } else { 0.0 };
            segments.push(Segment { ax: a[0], ay: a[1], dx, dy, inv_len2, s0, len });
            s0 += len;
        }
        let length = s0;
        let coarse = centre.iter().step_by(COARSE_STRIDE).copied().collect();

        let chunks = segments
            .chunks(CHUNK)
            .map(|c| {
                let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
                for s in c {
                    for (x, y) in [(s.ax, s.ay), (s.ax + s.dx, s.ay + s.dy)] {
                        x0 = x0.min(x);
                        y0 = y0.min(y);
                        x1 = x1.max(x);
                        y1 = y1.max(y);
                    }
                }
                let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
                let mut rad: f64 = 0.0;
                for s in c {
                    for (x, y) in [(s.ax, s.ay), (s.ax + s.dx, s.ay + s.dy)] {
                        rad = rad.max(((x - cx) * (x - cx) + (y - cy) * (y - cy)).sqrt());
                    }
                }
                [cx, cy, rad * (1.0 + 1e-12) + 1e-9]
            })
            .collect();

        let mut track = Track {
            centre,
            left,
            right,
            segments,
            length,
            coarse,
            gx0: 0.0,
            gy0: 0.0,
            nx: 0,
            ny: 0,
            cell_start: Vec::new(),
            cell_segs: Vec::new(),
            chunks,
        };
        track.build_grid();
        track
    }

    /// Fills the candidate grid. For a cell with centre c and half-diagonal h, the nearest segment
    /// s* of any point q in the cell satisfies dist(c, s*) ≤ min_s dist(c, s) + 2h, so those
    /// segments are the candidates (plus a tiny slack for rounding). Built in levels: blocks of
    /// `BLOCK`×`BLOCK` cells get candidates ([`Track::block_lists`]), and each cell filters its
    /// block's list (a superset: for a cell inside a block the cell's bound implies the block's).
    fn build_grid(&mut self) {
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for p in &self.centre {
            x0 = x0.min(p[0]);
            y0 = y0.min(p[1]);
            x1 = x1.max(p[0]);
            y1 = y1.max(p[1]);
        }
        let bsize = CELL * BLOCK as f64;
        let nbx = ((x1 - x0 + 2.0 * GRID_MARGIN) / bsize).ceil() as usize;
        let nby = ((y1 - y0 + 2.0 * GRID_MARGIN) / bsize).ceil() as usize;
        self.gx0 = x0 - GRID_MARGIN;
        self.gy0 = y0 - GRID_MARGIN;
        self.nx = nbx * BLOCK;
        self.ny = nby * BLOCK;
        let block_lists = self.block_lists(nbx, nby);
        let half_diag = 0.5 * CELL * core::f64::consts::SQRT_2;
        // One row of cells: each cell's candidate count and the candidates, in cell order.
        let row = |j: usize| {
            let (mut scratch, mut narrowed) = (Vec::new(), Vec::new());
            let (mut counts, mut segs) = (Vec::with_capacity(self.nx), Vec::<u16>::new());
            for i in 0..self.nx {
                let cx = self.gx0 + (i as f64 + 0.5) * CELL;
                let cy = self.gy0 + (j as f64 + 0.5) * CELL;
                let block = &block_lists[(j / BLOCK) * nbx + i / BLOCK];
                self.candidates(&mut scratch, block.iter().copied(), cx, cy, half_diag);
                self.refine(&mut scratch, &mut narrowed, cx, cy);
                counts.push(scratch.len() as u32);
                segs.extend(scratch.iter().map(|&(_, k)| k));
            }
            (counts, segs)
        };
        // Natively the rows are built in parallel on the current pool (each cell's list depends on
        // that cell only, so the grid is the same on any number of threads).
        #[cfg(not(target_arch = "wasm32"))]
        let rows: Vec<(Vec<u32>, Vec<u16>)> = {
            use rayon::prelude::*;
            (0..self.ny).into_par_iter().map(row).collect()
        };
        #[cfg(target_arch = "wasm32")]
        let rows: Vec<(Vec<u32>, Vec<u16>)> = (0..self.ny).map(row).collect();
        let mut starts = Vec::with_capacity(self.nx * self.ny + 1);
        let mut segs: Vec<u16> = Vec::with_capacity(rows.iter().map(|r| r.1.len()).sum());
        for (counts, row_segs) in rows {
            let mut at = segs.len() as u32;
            for c in counts {
                starts.push(at);
                at += c;
            }
            segs.extend_from_slice(&row_segs);
        }
        starts.push(segs.len() as u32);
        self.cell_start = starts;
        self.cell_segs = segs;
    }

    /// Keeps in `dist` the segments of `from` (in its order) that can be nearest to some point of
    /// the square with centre (cx, cy) and half-diagonal `half_diag`, with their distance to the
    /// centre: those within min distance + 2·half_diag (plus a tiny slack for rounding).
    fn candidates(
        &self,
        dist: &mut Vec<(f64, u16)>,
        from: impl Iterator<Item = u16>,
        cx: f64,
        cy: f64,
        half_diag: f64,
    ) {
        dist.clear();
        let mut best = f64::MAX;
        for k in from {
            let d = self.segments[k as usize].dist2(cx, cy).0.sqrt();
            best = best.min(d);
            dist.push((d, k));
        }
        let bound = best + 2.0 * half_diag + 1e-9 * (1.0 + best);
        dist.retain(|&(d, _)| d <= bound);
    }

    /// The candidate lists of the `nbx`×`nby` blocks, row by row. Each block filters the list of
    /// its superblock (`SUPER`×`SUPER` blocks, by brute force, with 1 mm more slack than the test
    /// needs), which holds every segment of the block's own list; as the superblock's list also
    /// holds the block centre's nearest segment, the filter keeps exactly the brute-force list
    /// (`tests::block_lists_equal_brute_force`) at about a tenth of its cost.
    fn block_lists(&self, nbx: usize, nby: usize) -> Vec<Vec<u16>> {
        const SUPER: usize = 4;
        let bsize = CELL * BLOCK as f64;
        let ssize = bsize * SUPER as f64;
        let super_half_diag = 0.5 * ssize * core::f64::consts::SQRT_2 + 1e-3;
        let nsx = nbx.div_ceil(SUPER);
        let mut scratch = Vec::with_capacity(self.segments.len());
        let mut supers: Vec<Vec<u16>> = Vec::with_capacity(nsx * nby.div_ceil(SUPER));
        for sj in 0..nby.div_ceil(SUPER) {
            for si in 0..nsx {
                let cx = self.gx0 + (si as f64 + 0.5) * ssize;
                let cy = self.gy0 + (sj as f64 + 0.5) * ssize;
                self.candidates(&mut scratch, 0..self.segments.len() as u16, cx, cy, super_half_diag);
                supers.push(scratch.iter().map(|&(_, k)| k).collect());
            }
        }
        let block_half_diag = 0.5 * bsize * core::f64::consts::SQRT_2;
        let mut lists = Vec::with_capacity(nbx * nby);
        for bj in 0..nby {
            for bi in 0..nbx {
                let cx = self.gx0 + (bi as f64 + 0.5) * bsize;
                let cy = self.gy0 + (bj as f64 + 0.5) * bsize;
                let from = supers[(bj / SUPER) * nsx + bi / SUPER].iter().copied();
                self.candidates(&mut scratch, from, cx, cy, block_half_diag);
                lists.push(scratch.iter().map(|&(_, k)| k).collect());
            }
        }
        lists
    }

    /// Narrows a cell's candidates (`list`, in increasing segment order) by splitting the cell
    /// into quarters `SPLITS` times over: a segment can be nearest to a point q of a square with
    /// centre c and half-diagonal h only if dist(c, s) ≤ min_s′ dist(c, s′) + 2h, each quarter
    /// keeps the segments of its parent's list that pass this test, and every q of the cell lies
    /// in some smallest square, so the union of their lists still holds every segment that is
    /// nearest (or tied) anywhere in the cell. The increasing order is kept (ties: lowest index).
    fn refine(&self, list: &mut Vec<(f64, u16)>, keep: &mut Vec<bool>, cx: f64, cy: f64) {
        // Sampled cars rarely get more than 5 m beyond the lane; farther cells keep the coarse list.
        if list.len() <= 2 || list.iter().all(|&(d, _)| d > REFINE_WITHIN) {
            return;
        }
        let segs: Vec<u16> = list.iter().map(|&(_, k)| k).collect();
        let all: Vec<u16> = (0..list.len() as u16).collect();
        keep.clear();
        keep.resize(list.len(), false);
        self.split(&segs, &all, cx, cy, CELL, SPLITS, keep);
        let mut kept = keep.iter();
        list.retain(|_| *kept.next().unwrap());
    }

    /// Quarters the square (centre, edge `size`) `depth` more times, each quarter keeping the
    /// positions (into `segs`) of `list` that pass the test; marks the smallest squares' lists in
    /// `keep`. See [`Track::refine`].
    #[allow(clippy::too_many_arguments)]
    fn split(&self, segs: &[u16], list: &[u16], cx: f64, cy: f64, size: f64, depth: usize, keep: &mut [bool]) {
        if depth == 0 || list.len() <= 1 {
            list.iter().for_each(|&i| keep[i as usize] = true);
            return;
        }
        let q = 0.25 * size;
        let half_diag = 0.25 * size * core::f64::consts::SQRT_2;
        let mut d2 = vec![0.0; list.len()];
        let mut child: Vec<u16> = Vec::with_capacity(list.len());
        for (ox, oy) in [(-q, -q), (q, -q), (-q, q), (q, q)] {
            let (qx, qy) = (cx + ox, cy + oy);
            let mut best2 = f64::MAX;
            for (d, &i) in d2.iter_mut().zip(list) {
                *d = self.segments[segs[i as usize] as usize].dist2(qx, qy).0;
                best2 = best2.min(*d);
            }
            // The test of `cand` on squared distances (both sides are non-negative); the slack
            // covers the rounding of either form.
            let best = best2.sqrt();
            let bound = best + 2.0 * half_diag + 1e-9 * (1.0 + best);
            let bound2 = bound * bound;
            child.clear();
            child.extend(list.iter().zip(&d2).filter(|&(_, &d)| d <= bound2).map(|(&i, _)| i));
            self.split(segs, &child, qx, qy, 0.5 * size, depth - 1, keep);
        }
    }

    /// Centre-line points (m), in driving order (clockwise); the loop closes back to the first.
    pub fn centre(&self) -> &[[f64; 2]] {
        &self.centre
    }

    /// Left boundary points (centre + w·n̂, n̂ the left normal of the driving direction).
    pub fn left(&self) -> &[[f64; 2]] {
        &self.left
    }

    /// Right boundary points (centre − w·n̂).
    pub fn right(&self) -> &[[f64; 2]] {
        &self.right
    }

    /// Lane half-width w (m), 15.
    pub fn half_width(&self) -> f64 {
        HALF_WIDTH
    }

    /// Length (m) of the closed centre line, including the closing segment (≈ 1186.6 m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Distance (m) between the last and the first centre-line point (≈ 0.04 m).
    pub fn closure_gap(&self) -> f64 {
        let (a, b) = (self.centre[0], self.centre[self.centre.len() - 1]);
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
    }

    /// The reference's coarse centre line: every 20th point from the first (48 points).
    pub fn coarse_points(&self) -> &[[f64; 2]] {
        &self.coarse
    }

    /// Distance from (x, y) to the centre line under `mode`.
    #[inline]
    pub fn distance(&self, x: f64, y: f64, mode: DistanceMode) -> f64 {
        match mode {
            DistanceMode::Exact => self.nearest(x, y).distance,
            DistanceMode::Coarse => self.coarse_distance(x, y),
        }
    }

    /// Exact nearest point on the closed centre line: O(1) amortised via the grid, and equal to
    /// [`Track::nearest_brute_force`] (same arithmetic, same tie-breaking: lowest segment index).
    #[inline]
    pub fn nearest(&self, x: f64, y: f64) -> Nearest {
        let fi = (x - self.gx0) / CELL;
        let fj = (y - self.gy0) / CELL;
        if fi >= 0.0 && fj >= 0.0 && fi < self.nx as f64 && fj < self.ny as f64 {
            let cell = (fj as usize) * self.nx + fi as usize;
            let lo = self.cell_start[cell] as usize;
            let hi = self.cell_start[cell + 1] as usize;
            // Branch-free minimum: the candidates' order is data-dependent, so a branch on
            // "nearer" mispredicts about half the time.
            let mut best = (f64::MAX, 0.0, 0usize);
            for &k in &self.cell_segs[lo..hi] {
                let k = k as usize;
                let (d2, t) = self.segments[k].dist2(x, y);
                let nearer = d2 < best.0;
                best.0 = if nearer { d2 } else { best.0 };
                best.1 = if nearer { t } else { best.1 };
                best.2 = if nearer { k } else { best.2 };
            }
            self.finish(best)
        } else {
            self.nearest_far(x, y)
        }
    }

    /// [`Track::distance`] of every lane at once, to the same bits: inside the grid the lanes
    /// walk their cells' candidate lists together (a lane whose list is shorter repeats its last
    /// candidate), so the point–segment arithmetic and the running minimum run lane-wise; lanes
    /// outside the grid, and the coarse mode, are answered one by one.
    #[inline(always)]
    pub fn distance_lanes<L: Lane>(&self, x: L, y: L, mode: DistanceMode) -> L {
        let w = L::WIDTH;
        let (mut xs, mut ys, mut out) = ([0.0; 64], [0.0; 64], [0.0; 64]);
        x.write_to(&mut xs);
        y.write_to(&mut ys);
        if mode == DistanceMode::Coarse {
            for j in 0..w {
                out[j] = self.coarse_distance(xs[j], ys[j]);
            }
            return L::from_slice(&out);
        }
        let (mut lo, mut len) = ([0usize; 64], [0usize; 64]);
        let mut longest = 0;
        let mut outside = false;
        for j in 0..w {
            let fi = (xs[j] - self.gx0) / CELL;
            let fj = (ys[j] - self.gy0) / CELL;
            if fi >= 0.0 && fj >= 0.0 && fi < self.nx as f64 && fj < self.ny as f64 {
                let cell = (fj as usize) * self.nx + fi as usize;
                lo[j] = self.cell_start[cell] as usize;
                len[j] = self.cell_start[cell + 1] as usize - lo[j];
                longest = longest.max(len[j]);
            } else {
                outside = true;
            }
        }
        let mut best = L::splat(f64::MAX);
        let (mut ax, mut ay, mut dx, mut dy, mut inv) = ([0.0; 64], [0.0; 64], [0.0; 64], [0.0; 64], [0.0; 64]);
        for c in 0..longest {
            for j in 0..w {
                // An empty list (outside the grid) reads segment 0; that lane is replaced below.
                let k = if len[j] > 0 { self.cell_segs[lo[j] + c.min(len[j] - 1)] as usize } else { 0 };
                let s = &self.segments[k];
                (ax[j], ay[j], dx[j], dy[j], inv[j]) = (s.ax, s.ay, s.dx, s.dy, s.inv_len2);
            }
            let (dxl, dyl) = (L::from_slice(&dx), L::from_slice(&dy));
            let wx = x - L::from_slice(&ax);
            let wy = y - L::from_slice(&ay);
            let t = ((wx * dxl + wy * dyl) * L::from_slice(&inv)).clamp_to(0.0, 1.0);
            let ex = wx - t * dxl;
            let ey = wy - t * dyl;
            let d2 = ex * ex + ey * ey;
            best = L::select(d2.lt(best), d2, best);
        }
        let mut d = best.sqrt();
        if outside {
            for j in 0..w {
                if len[j] == 0 {
                    d.set(j, self.nearest(xs[j], ys[j]).distance);
                }
            }
        }
        d
    }

    /// Branch-and-bound over segment chunks (points outside the grid); exact.
    fn nearest_far(&self, x: f64, y: f64) -> Nearest {
        // Lower bound per chunk; visit chunks in increasing bound order (selection on a stack
        // array, so no allocation).
        const MAX_CHUNKS: usize = 128;
        let nc = self.chunks.len();
        if nc > MAX_CHUNKS {
            return self.nearest_brute_force(x, y);
        }
        let mut lb = [0.0f64; MAX_CHUNKS];
        for (l, c) in lb.iter_mut().zip(&self.chunks) {
            let d = ((x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1])).sqrt() - c[2];
            *l = if d > 0.0 { d * d } else { 0.0 };
        }
        let mut best = (f64::MAX, 0.0, 0usize);
        loop {
            let mut ci = usize::MAX;
            let mut cl = f64::MAX;
            for (i, &l) in lb[..nc].iter().enumerate() {
                if l < cl {
                    cl = l;
                    ci = i;
                }
            }
            // Chunks whose bound is not below the best cannot hold a strictly nearer segment,
            // but may hold an equally near one with a lower index: keep scanning ties.
            if ci == usize::MAX || cl > best.0 {
                break;
            }
            lb[ci] = f64::MAX;
            let lo = ci * CHUNK;
            let hi = (lo + CHUNK).min(self.segments.len());
            for k in lo..hi {
                let (d2, t) = self.segments[k].dist2(x, y);
                if d2 < best.0 || (d2 == best.0 && k < best.2) {
                    best = (d2, t, k);
                }
            }
        }
        self.finish(best)
    }

    /// Exact nearest point by scanning every segment (for tests and as the definition).
    pub fn nearest_brute_force(&self, x: f64, y: f64) -> Nearest {
        let mut best = (f64::MAX, 0.0, 0usize);
        for (k, s) in self.segments.iter().enumerate() {
            let (d2, t) = s.dist2(x, y);
            if d2 < best.0 {
                best = (d2, t, k);
            }
        }
        self.finish(best)
    }

    #[inline(always)]
    fn finish(&self, (d2, t, k): (f64, f64, usize)) -> Nearest {
        let s = &self.segments[k];
        let mut progress = s.s0 + t * s.len;
        if progress >= self.length {
            progress -= self.length;
        }
        Nearest { distance: d2.sqrt(), progress, segment: k }
    }

    /// The reference implementation's distance (mpopis-facts.md §4.2): nearest of the 48 coarse
    /// points p1, its nearer cyclic neighbour p2, distance to the infinite line p1–p2.
    pub fn coarse_distance(&self, x: f64, y: f64) -> f64 {
        let c = &self.coarse;
        let n = c.len();
        let d2 = |p: [f64; 2]| (p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y);
        let mut i1 = 0;
        let mut b = f64::MAX;
        for (i, &p) in c.iter().enumerate() {
            let d = d2(p);
            if d < b {
                b = d;
                i1 = i;
            }
        }
        let prev = (i1 + n - 1) % n;
        let next = (i1 + 1) % n;
        let i2 = if d2(c[next]) < d2(c[prev]) { next } else { prev };
        let (p1, p2) = (c[i1], c[i2]);
        let (ux, uy) = (p2[0] - p1[0], p2[1] - p1[1]);
        let t = ((x - p1[0]) * ux + (y - p1[1]) * uy) / (ux * ux + uy * uy);
        let (ex, ey) = (p1[0] + t * ux - x, p1[1] + t * uy - y);
        (ex * ex + ey * ey).sqrt()
    }

    /// Centre-line point at arc length `s` (m, taken modulo the length).
    pub fn point_at(&self, s: f64) -> [f64; 2] {
        let mut s = s % self.length;
        if s < 0.0 {
            s += self.length;
        }
        // Binary search for the segment containing s.
        let k = match self.segments.binary_search_by(|seg| seg.s0.partial_cmp(&s).unwrap()) {
            Ok(k) => k,
            Err(k) => k.saturating_sub(1),
        };
        let seg = &self.segments[k];
        let t = if seg.len > 0.0 { ((s - seg.s0) / seg.len).clamp(0.0, 1.0) } else { 0.0 };
        [seg.ax + t * seg.dx, seg.ay + t * seg.dy]
    }

    /// Approximate grid size: (cells, stored candidate entries), for diagnostics.
    pub fn grid_stats(&self) -> (usize, usize) {
        (self.nx * self.ny, self.cell_segs.len())
    }

    /// The candidate grid's origin (x, y) and cell edge (m), for tests of its lists.
    pub fn grid_geometry(&self) -> (f64, f64, f64) {
        (self.gx0, self.gy0, CELL)
    }
}

impl Default for Track {
    fn default() -> Self {
        Track::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid built on one thread is the grid built on two (natively: wasm has no threads).
    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn grid_does_not_depend_on_threads() {
        let on = |n| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap().install(Track::new);
        let (one, two) = (on(1), on(2));
        assert_eq!(one.cell_start, two.cell_start);
        assert_eq!(one.cell_segs, two.cell_segs);
        assert_eq!(one.cell_start.len(), one.nx * one.ny + 1);
        assert_eq!(*one.cell_start.last().unwrap() as usize, one.cell_segs.len());
    }

    /// Every block's list from its superblock is the list a scan of all segments gives.
    #[test]
    fn block_lists_equal_brute_force() {
        let track = Track::new();
        let (nbx, nby) = (track.nx / BLOCK, track.ny / BLOCK);
        let bsize = CELL * BLOCK as f64;
        let half_diag = 0.5 * bsize * core::f64::consts::SQRT_2;
        let lists = track.block_lists(nbx, nby);
        assert_eq!(lists.len(), nbx * nby);
        let mut scratch = Vec::new();
        let mut nonempty = 0;
        for bj in 0..nby {
            for bi in 0..nbx {
                let cx = track.gx0 + (bi as f64 + 0.5) * bsize;
                let cy = track.gy0 + (bj as f64 + 0.5) * bsize;
                track.candidates(&mut scratch, 0..track.segments.len() as u16, cx, cy, half_diag);
                let brute: Vec<u16> = scratch.iter().map(|&(_, k)| k).collect();
                assert_eq!(lists[bj * nbx + bi], brute, "block ({bi}, {bj})");
                nonempty += usize::from(!brute.is_empty());
            }
        }
        assert_eq!(nonempty, nbx * nby, "every block has a nearest segment");
    }
}
