//! Monte Carlo localisation (`robot::mcl`) on a simulated Boe-Bot driving a shipped map.
//!
//! The drive mirrors the simulator (`robot::sim`): its kinematics and constants, its
//! heading-then-drive controller acting on the odometry, each wheel's speed perturbed by the
//! relative noise every 20 ms tick, and its IR fan (13 beams 7.5° apart about the bearing to the
//! waypoint, out to the IR range, the first point the simulator's own `world_blocked` calls
//! blocked, kept 0.6 cm inside the cell it hit, reported in the odometry frame and rounded to whole
//! cm). The host sees what the protocol carries: an odometry pose rounded to whole cm and
//! degrees every 12 ticks (`POSE`, about every 250 ms), and a fan of `OBST` points with every
//! second pose. With `feedback` it sets the robot's odometry to the filter's estimate after each
//! correction (`SETPOSE`, rounded), as a navigator would.

use std::f64::consts::PI;
use std::path::Path;

use acotc::experiment::{SeededRng, rng};
use acotc::map::{Cell, GridMap, cell_of_cm, formats};
use acotc::robot::mcl::{Mcl, MclConfig, MclError, Reading};
use acotc::robot::sim::{
    DEFAULT_SENSOR_RANGE_CM, Pose, REACH_TOL_CM, SimConfig, SimRobot, TICK_S, TOP_SPEED_CM_S, TRACK_CM,
};
use proptest::prelude::*;
use rand::RngExt;

fn load(name: &str) -> GridMap {
    formats::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps").join(name)).expect("a shipped map")
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

fn gauss(r: &mut SeededRng) -> f64 {
    let u1: f64 = r.random::<f64>().max(1e-12);
    let u2: f64 = r.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

/// The simulator's differential-drive step.
fn integrate(p: &mut Pose, vl: f64, vr: f64) {
    let v = (vl + vr) / 2.0;
    let w = (vr - vl) / TRACK_CM;
    p.x += v * p.theta.cos() * TICK_S;
    p.y += v * p.theta.sin() * TICK_S;
    p.theta = wrap(p.theta + w * TICK_S);
}

/// A pose as the protocol carries it: whole cm and whole degrees.
fn rounded(p: Pose) -> Pose {
    let deg = (p.theta.to_degrees().round() as i32).rem_euclid(360);
    Pose { x: p.x.round(), y: p.y.round(), theta: wrap(f64::from(deg).to_radians()) }
}

/// The simulated body: the true pose, the odometry, the world's blocked test.
struct Bot {
    world: SimRobot,
    cell_cm: f64,
    truth: Pose,
    odo: Pose,
    rng: SeededRng,
    noise: f64,
}

impl Bot {
    /// The wheel speeds towards waypoint `(wx, wy)` (the simulator's controller on the
    /// odometry), or `None` when it is reached.
    fn wheels(&self, (wx, wy): (f64, f64)) -> Option<(f64, f64, f64, f64)> {
        let (dx, dy) = (wx - self.odo.x, wy - self.odo.y);
        let dist = dx.hypot(dy);
        if dist <= REACH_TOL_CM {
            return None;
        }
        let err = wrap(dy.atan2(dx) - self.odo.theta);
        let (v, w) = if err.abs() > 8f64.to_radians() {
            (0.0, err.signum() * (TOP_SPEED_CM_S / TRACK_CM).min(6.0 * err.abs()))
        } else {
            ((2.0 * dist + 2.0).min(TOP_SPEED_CM_S), 6.0 * err)
        };
        let (mut vl, mut vr) = (v - w * TRACK_CM / 2.0, v + w * TRACK_CM / 2.0);
        let m = vl.abs().max(vr.abs());
        if m > TOP_SPEED_CM_S {
            vl *= TOP_SPEED_CM_S / m;
            vr *= TOP_SPEED_CM_S / m;
        }
        Some((vl, vr, err, dist))
    }

    /// The simulator's look-ahead: an obstacle on the line along `bearing` (map frame, from the
    /// true pose) within `dist` cm or the IR range.
    fn blocked_ahead(&self, bearing: f64, dist: f64) -> bool {
        let step = self.world.grace() / 2.0;
        let look = dist.min(DEFAULT_SENSOR_RANGE_CM).max(1.0f64.min(self.cell_cm / 4.0));
        let mut s = step;
        while s <= look {
            if self.world.world_blocked(self.truth.x + s * bearing.cos(), self.truth.y + s * bearing.sin()) {
                return true;
            }
            s += step;
        }
        false
    }

    /// One tick; false when the true body would enter an obstacle (then nothing moves).
    fn tick(&mut self, vl: f64, vr: f64) -> bool {
        let (tl, tr) = (vl * (1.0 + gauss(&mut self.rng) * self.noise), vr * (1.0 + gauss(&mut self.rng) * self.noise));
        let (t0, o0) = (self.truth, self.odo);
        integrate(&mut self.odo, vl, vr);
        integrate(&mut self.truth, tl, tr);
        if self.world.world_blocked(self.truth.x, self.truth.y) {
            self.truth = t0;
            self.odo = o0;
            return false;
        }
        true
    }

    /// The IR fan about `bearing` (map frame, from the true pose): the points it reports, in the
    /// odometry frame, rounded to whole cm.
    fn fan(&self, bearing: f64) -> Vec<[f64; 2]> {
        let c = self.cell_cm;
        let step = self.world.grace() / 2.0;
        let (mut cells, mut points): (Vec<Cell>, Vec<[f64; 2]>) = (Vec::new(), Vec::new());
        for k in -6..=6 {
            let a = bearing + f64::from(k) * 7.5f64.to_radians();
            let mut s = step;
            while s <= DEFAULT_SENSOR_RANGE_CM {
                let (x, y) = (self.truth.x + s * a.cos(), self.truth.y + s * a.sin());
                if self.world.world_blocked(x, y) {
                    let cell = cell_of_cm(x, y, c);
                    if !cells.contains(&cell) {
                        cells.push(cell);
                        let m = 0.6f64.min(c / 4.0);
                        let (x0, y0) = (f64::from(cell.0) * c, f64::from(cell.1) * c);
                        let p = (x.clamp(x0 + m, x0 + c - m), y.clamp(y0 + m, y0 + c - m));
                        let o = self.to_odo(p);
                        points.push([o.0.round(), o.1.round()]);
                    }
                    break;
                }
                s += step;
            }
        }
        points.truncate(12);
        points
    }

    fn to_odo(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let (rx, ry) = (x - self.truth.x, y - self.truth.y);
        let (s, c) = wrap(self.odo.theta - self.truth.theta).sin_cos();
        (self.odo.x + c * rx - s * ry, self.odo.y + s * rx + c * ry)
    }
}

/// A drive's settings.
#[derive(Clone, Copy)]
struct Drive {
    seed: u64,
    noise: f64,
    feedback: bool,
    /// Moves the true pose by (dx, dy) cm at the first pose report after this many corrections.
    kidnap: Option<(usize, f64, f64)>,
    /// Recovery on (augmented MCL) or off.
    recovery: bool,
}

/// What a drive recorded.
struct Trace {
    /// Per correction: the estimate's position error, cm.
    errors: Vec<f64>,
    /// At the end: the estimate's error, the error of the odometry alone (the increments
    /// composed from the start, never corrected), cm.
    final_error: f64,
    odometry_error: f64,
    /// The particles at the end (x, y, θ, weight).
    particles: Vec<(f64, f64, f64, f64)>,
    /// Index into `errors` of the first correction after the kidnap.
    kidnapped_at: Option<usize>,
    /// The estimate's error right after the kidnap, cm.
    kidnap_error: f64,
    /// Every particle free and the weights normalised after every step.
    invariants_held: bool,
    /// The drive reached its last waypoint.
    finished: bool,
}

/// Two loops along the walls of rooms50's top-left room, 6 cm from them, ending in a corner.
const ROUTE: [(f64, f64); 10] = [
    (58.0, 6.0),
    (58.0, 94.0),
    (6.0, 94.0),
    (6.0, 6.0),
    (58.0, 6.0),
    (58.0, 94.0),
    (6.0, 94.0),
    (6.0, 6.0),
    (58.0, 6.0),
    (58.0, 20.0),
];

fn err(a: Pose, b: Pose) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

fn invariants(f: &Mcl) -> bool {
    let sum: f64 = f.particles().iter().map(|p| p.weight).sum();
    (sum - 1.0).abs() < 1e-9 && f.particles().iter().all(|p| !f.is_blocked(p.pose.x, p.pose.y))
}

fn drive(map: &GridMap, d: Drive) -> Trace {
    let start = Pose { x: 10.0, y: 6.0, theta: 0.0 };
    let mut cfg = MclConfig::for_robot(d.noise, DEFAULT_SENSOR_RANGE_CM, 0.0);
    cfg.seed = d.seed;
    if !d.recovery {
        cfg.recovery.alpha_slow = 0.0;
    }
    let mut f = Mcl::new(map, cfg, start).expect("a filter");
    let mut bot = Bot {
        world: SimRobot::new(SimConfig::new(map.clone())),
        cell_cm: map.cell_size_cm(),
        truth: start,
        odo: start,
        rng: rng(d.seed ^ 0x5eed),
        noise: d.noise,
    };
    let (mut reported, mut dead) = (rounded(bot.odo), start);
    let (mut errors, mut kidnapped_at, mut kidnap_error, mut ok) = (Vec::new(), None, 0.0, true);
    let (mut wp, mut ticks, mut reports, mut waited) = (0, 0usize, 0usize, 0);
    // The true pose at the last fan: a robot that has not moved since sends no new one.
    let mut last_fan: Option<Pose> = None;
    while wp < ROUTE.len() && ticks < 20_000 {
        let Some((vl, vr, heading_err, dist)) = bot.wheels(ROUTE[wp]) else {
            wp += 1;
            continue;
        };
        // An obstacle ahead: the robot stops and waits. Its host gives up a waypoint it has
        // waited for two seconds (a navigator would replan).
        if bot.blocked_ahead(wrap(bot.truth.theta + heading_err), dist) {
            waited += 1;
            if waited >= 100 {
                wp += 1;
                waited = 0;
            }
        } else {
            bot.tick(vl, vr);
            waited = 0;
        }
        ticks += 1;
        if ticks % 12 != 0 {
            continue;
        }
        reports += 1;
        if let Some((after, dx, dy)) = d.kidnap
            && kidnapped_at.is_none()
            && errors.len() >= after
        {
            bot.truth.x += dx;
            bot.truth.y += dy;
            assert!(!bot.world.world_blocked(bot.truth.x, bot.truth.y), "kidnapped into free space");
            kidnapped_at = Some(errors.len());
            kidnap_error = err(f.estimate().pose, bot.truth);
        }
        let now = rounded(bot.odo);
        f.predict(reported, now).expect("finite odometry");
        // The odometry alone: the same increment composed onto the uncorrected pose.
        let (s, c) = wrap(dead.theta - reported.theta).sin_cos();
        let (ex, ey) = (now.x - reported.x, now.y - reported.y);
        dead = Pose {
            x: dead.x + c * ex - s * ey,
            y: dead.y + s * ex + c * ey,
            theta: wrap(dead.theta + now.theta - reported.theta),
        };
        reported = now;
        ok &= invariants(&f);
        if reports % 2 != 0 || last_fan == Some(bot.truth) {
            continue;
        }
        last_fan = Some(bot.truth);
        let readings: Vec<Reading> = bot
            .fan(wrap(bot.truth.theta + heading_err))
            .into_iter()
            .map(|p| Reading::from_odometry_point(now, p))
            .collect();
        f.correct(&readings).expect("finite readings");
        ok &= invariants(&f);
        let e = f.estimate();
        errors.push(err(e.pose, bot.truth));
        if d.feedback {
            bot.odo = rounded(e.pose);
            reported = bot.odo;
        }
    }
    let particles = f.particles().iter().map(|p| (p.pose.x, p.pose.y, p.pose.theta, p.weight)).collect();
    Trace {
        errors,
        final_error: err(f.estimate().pose, bot.truth),
        odometry_error: err(dead, bot.truth),
        particles,
        kidnapped_at,
        kidnap_error,
        invariants_held: ok,
        finished: wp == ROUTE.len(),
    }
}

fn plain(seed: u64) -> Drive {
    Drive { seed, noise: 0.05, feedback: true, kidnap: None, recovery: true }
}

#[test]
fn converges_from_a_known_start_under_noise() {
    let map = load("rooms50.json");
    let runs: Vec<Trace> = (1..=5).map(|s| drive(&map, plain(s))).collect();
    assert!(runs.iter().all(|t| t.finished), "every drive reaches its last waypoint");
    let mean = |v: &dyn Fn(&Trace) -> f64| runs.iter().map(v).sum::<f64>() / runs.len() as f64;
    let (filter, odometry) = (mean(&|t| t.final_error), mean(&|t| t.odometry_error));
    let worst = runs.iter().map(|t| t.final_error).fold(0.0, f64::max);
    let along = mean(&|t| t.errors.iter().sum::<f64>() / t.errors.len() as f64);
    eprintln!(
        "final error: filter {filter:.2} cm (worst {worst:.2}), odometry {odometry:.2} cm; along the drive {along:.2} cm"
    );
    assert!(filter <= 2.0, "mean final error {filter:.2} cm");
    assert!(worst <= 4.0, "worst final error {worst:.2} cm");
    assert!(odometry > 2.0 * filter, "odometry {odometry:.2} cm against the filter's {filter:.2} cm");
}

/// Corrections after the kidnap until the error is below 3 cm.
fn recovery_time(t: &Trace) -> Option<usize> {
    let k = t.kidnapped_at.expect("kidnapped");
    let e = &t.errors[k..];
    e.iter().position(|&x| x < 3.0)
}

#[test]
fn recovers_after_a_kidnap() {
    let map = load("rooms50.json");
    let mut times = Vec::new();
    for seed in 1..=5 {
        // On the second loop, 15.3 cm off (3 cm along, 15 cm away from the top wall).
        let kidnap = Some((40, 3.0, 15.0));
        let on = drive(&map, Drive { kidnap, ..plain(seed) });
        let off = drive(&map, Drive { kidnap, recovery: false, ..plain(seed) });
        let (t_on, t_off) = (recovery_time(&on), recovery_time(&off));
        eprintln!(
            "seed {seed}: {:.1} cm off after the kidnap; below 3 cm after {t_on:?} corrections with the recovery, {t_off:?} without; final error {:.2} cm",
            on.kidnap_error, on.final_error
        );
        assert!(on.kidnap_error > 10.0, "the kidnap is not told to the filter");
        let t = t_on.expect("recovers");
        assert!(t <= 40, "below 3 cm after {t} corrections");
        assert!(on.finished && on.final_error <= 5.0, "final error {:.2} cm", on.final_error);
        times.push(t);
    }
    eprintln!("corrections to recover: {times:?}");
}

#[test]
fn particles_stay_free_and_weights_stay_normalised() {
    let map = load("rooms50.json");
    let t = drive(&map, Drive { kidnap: Some((40, 3.0, 15.0)), ..plain(9) });
    assert!(t.invariants_held);
}

#[test]
fn seeded_runs_are_identical() {
    let map = load("rooms50.json");
    let (a, b) = (drive(&map, plain(4)), drive(&map, plain(4)));
    assert_eq!(a.particles, b.particles);
    assert_eq!(a.errors, b.errors);
    assert_ne!(drive(&map, plain(5)).particles, a.particles);
}

/// A small map with a few obstacles for the properties.
fn small_map(bits: u64) -> GridMap {
    let mut m = GridMap::new(12, 12).expect("valid size");
    for i in 0..64 {
        if bits >> i & 1 == 1 {
            m.set_obstacle((2 + (i % 8), 2 + (i / 8)), true);
        }
    }
    m
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn any_motion_and_readings_keep_the_particles_free_and_the_weights_normalised(
        bits in any::<u64>(),
        seed in any::<u64>(),
        steps in prop::collection::vec(((-6.0f64..6.0), (-6.0f64..6.0), (-4.0f64..4.0), prop::collection::vec((0.0f64..20.0, -4.0f64..4.0), 0..14)), 1..12),
    ) {
        let map = small_map(bits & 0x0000_ffff_0000_ffff);
        let cfg = MclConfig { particles: 200, seed, ..MclConfig::default() };
        let mut f = Mcl::new(&map, cfg, Pose { x: 4.0, y: 4.0, theta: 0.0 }).expect("a filter");
        let mut odo = Pose::default();
        for (dx, dy, dth, rs) in steps {
            let next = Pose { x: odo.x + dx, y: odo.y + dy, theta: odo.theta + dth };
            f.predict(odo, next).expect("finite");
            odo = next;
            prop_assert!(invariants(&f));
            let readings: Vec<Reading> = rs.iter().map(|&(r, b)| Reading { range_cm: r, bearing_rad: b }).collect();
            let c = f.correct(&readings).expect("finite");
            prop_assert!(c.used <= readings.len());
            prop_assert!(invariants(&f));
            let e = f.estimate();
            prop_assert!(e.pose.x.is_finite() && e.pose.theta.is_finite() && e.spread_cm().is_finite());
            prop_assert!(e.n_eff >= 1.0 - 1e-9 && e.n_eff <= 200.0 + 1e-9);
        }
    }

    #[test]
    fn a_reading_reproduces_its_point(x in -100.0f64..100.0, y in -100.0f64..100.0, th in -7.0f64..7.0, r in 0.01f64..50.0, b in -3.1f64..3.1) {
        let odo = Pose { x, y, theta: th };
        let p = [x + r * (th + b).cos(), y + r * (th + b).sin()];
        let reading = Reading::from_odometry_point(odo, p);
        prop_assert!((reading.range_cm - r).abs() < 1e-9);
        prop_assert!(wrap(reading.bearing_rad - b).abs() < 1e-9);
    }

    #[test]
    fn non_finite_input_is_an_error_not_a_panic(v in prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1.0])) {
        let map = small_map(0);
        let mut f = Mcl::new(&map, MclConfig::default(), Pose { x: 4.0, y: 4.0, theta: 0.0 }).expect("a filter");
        let reading = Reading { range_cm: v, bearing_rad: 0.0 };
        let refused = matches!(f.correct(&[reading]), Err(MclError::NotFinite { .. }));
        prop_assert!(refused);
        if !v.is_finite() {
            let bad = Pose { x: v, y: 0.0, theta: 0.0 };
            prop_assert!(f.predict(Pose::default(), bad).is_err());
            let bad = Pose { x: 4.0, y: 4.0, theta: v };
            prop_assert!(Mcl::new(&map, MclConfig::default(), bad).is_err());
        }
        prop_assert!(invariants(&f));
    }
}

/// A navigation of the simulated Boe-Bot on `name` (planned on the world it drives), the host
/// localising it with the filter; the navigator's report and the simulator's truth.
fn navigate_with_the_filter(name: &str, noise: f64, seed: u64, protocol: u16) -> acotc::robot::mission::MissionReport {
    navigate_with_the_filter_and(name, noise, seed, protocol, acotc::robot::sim::FaultPlan::default())
}

/// The same, with a fault injected on the robot's side.
fn navigate_with_the_filter_and(
    name: &str,
    noise: f64,
    seed: u64,
    protocol: u16,
    faults: acotc::robot::sim::FaultPlan,
) -> acotc::robot::mission::MissionReport {
    use acotc::robot::mission::{Mission, RobotSpec, run};
    use acotc::robot::navigator::NavConfig;
    let map = load(name);
    let mut sim = SimConfig::new(map.clone());
    // 10× real time: fast enough for a test, slow enough that an unoptimised host keeps up
    // with the readings.
    sim.time_scale = 10.0;
    sim.noise = noise;
    sim.seed = seed;
    sim.protocol = protocol;
    sim.faults = faults;
    let mcl = MclConfig { seed, ..MclConfig::for_robot(noise, sim.sensor_range_cm, 0.0) };
    let mission = Mission {
        params: acotc::aco::Params::recommended_for_robot(acotc::aco::Algorithm::default()),
        map,
        seed,
        nav: NavConfig { mcl: Some(mcl), ..NavConfig::default() },
        robot: RobotSpec::Simulated(Box::new(sim)),
    };
    run(mission, &std::sync::atomic::AtomicBool::new(false), &mut |_| {}).expect("the mission starts")
}

#[test]
fn a_navigation_localised_by_the_filter_arrives_where_it_believes_it_is() {
    for seed in [1, 2] {
        let r = navigate_with_the_filter("cluttered50.json", 0.10, seed, acotc::robot::protocol::VERSION);
        assert_eq!(r.nav.outcome, acotc::robot::events::Outcome::Reached, "seed {seed}: {:?}", r.nav.outcome);
        let truth = r.truth.expect("the simulator's truth");
        assert_eq!(truth.status.collisions, 0, "seed {seed}");
        let e = truth.pose_error().expect("poses while driving");
        assert!(e.last <= 4.0, "seed {seed}: the estimate ends {:.1} cm from the truth", e.last);
        let l = &r.nav.localization;
        assert_eq!(l.particles, acotc::robot::mcl::DEFAULT_PARTICLES);
        assert!(l.corrections > 10, "seed {seed}: the side readings and the stops weigh the particles: {l:?}");
        assert!(l.final_spread_cm < 5.0, "seed {seed}: {l:?}");
        assert!(l.looks >= 1, "seed {seed}: the target lies 6 cm from two map edges: {l:?}");
        assert!(!l.clouds.is_empty() && l.clouds.iter().all(|c| !c.points.is_empty() && c.points.len() <= 300));
    }
}

#[test]
fn an_old_robot_without_side_readings_is_localised_from_its_stops() {
    let r = navigate_with_the_filter("cluttered50.json", 0.05, 3, 1);
    assert_eq!(r.nav.outcome, acotc::robot::events::Outcome::Reached, "{:?}", r.nav.outcome);
    assert_eq!(r.nav.side_readings, 0, "a version 1 robot sends no SIDE");
    assert_eq!(r.nav.localization.fixes_driving, 0, "no SETPOSE while driving without side readings");
    assert_eq!(r.nav.localization.looks, 0, "no look around at the target without side readings");
    let truth = r.truth.expect("the simulator's truth");
    assert_eq!(truth.status.collisions, 0);
}

#[test]
fn a_robot_that_resets_mid_route_stays_localised() {
    // After two waypoints the robot resets: its odometry restarts at its power-up pose (0, 0, 0)
    // where it stands, and its next pose report is from there. That jump is no motion: the host
    // restores the pose with SETPOSE, and the particles stay where the robot is.
    let faults = acotc::robot::sim::FaultPlan {
        kind: Some(acotc::robot::sim::FaultKind::Reset),
        after: 2,
        ..acotc::robot::sim::FaultPlan::default()
    };
    let r = navigate_with_the_filter_and("cluttered50.json", 0.05, 4, acotc::robot::protocol::VERSION, faults);
    assert_eq!(r.nav.recoveries, 1, "the reset was noticed");
    assert_eq!(r.nav.outcome, acotc::robot::events::Outcome::Reached, "{:?}", r.nav.outcome);
    let truth = r.truth.expect("the simulator's truth");
    assert_eq!(truth.status.collisions, 0);
    // (The robot's own odometry is at its power-up pose until the SETPOSE lands: the largest
    // error says nothing about the filter.)
    let e = truth.pose_error().expect("poses while driving");
    assert!(e.last <= 4.0, "the estimate ends {:.1} cm from the truth", e.last);
    let l = &r.nav.localization;
    assert!(l.final_spread_cm < 5.0, "{l:?}");
}
