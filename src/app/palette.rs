//! The window's colours: the map texture, the routes, Mode II's overlays, the ants and the
//! pheromone heat ramp (one definition for the canvas, its legend, the PNG export and the plots).

use egui::Color32;

/// Colours of the map texture.
pub const FREE: Color32 = Color32::from_rgb(246, 245, 240);
/// Obstacle colour.
pub const OBSTACLE: Color32 = Color32::from_rgb(48, 52, 64);
/// A free cell at the C-space border on the clearance layer (penalty 1; further out it fades
/// to [`FREE`]).
pub const CLEARANCE: Color32 = Color32::from_rgb(120, 160, 220);
/// Inflated (not in C-space) colour.
pub const INFLATED: Color32 = Color32::from_rgb(200, 186, 168);
/// Best route colour.
pub const BEST: Color32 = Color32::from_rgb(20, 70, 200);
/// Mode II route colour.
pub const ROUTE: Color32 = Color32::from_rgb(0, 150, 170);
/// Reported obstacle colour.
pub const REPORTED: Color32 = Color32::from_rgb(220, 30, 30);
/// Hidden (world-only) obstacle outline colour.
pub const HIDDEN: Color32 = Color32::from_rgb(150, 60, 200);
/// The robot's trail colour.
pub const TRAIL: Color32 = Color32::from_rgb(240, 120, 0);
/// The particle filter's particles (Mode II with the particle filter on).
pub const PARTICLE: Color32 = Color32::from_rgba_premultiplied(20, 70, 200, 160);
/// Mode II drivable path colour.
pub const DRIVEN: Color32 = Color32::from_rgb(230, 60, 150);
/// Shortest (optimal length) route colour.
pub const OPTIMAL: Color32 = Color32::from_rgb(0, 150, 60);
/// Best-cost route colour (the cheapest route by the fuzzy cost).
pub const BEST_COST: Color32 = Color32::from_rgb(140, 40, 190);

/// A distinct colour for ant `i`.
pub fn ant_color(i: usize) -> Color32 {
    const P: [Color32; 10] = [
        Color32::from_rgb(230, 97, 0),
        Color32::from_rgb(200, 30, 140),
        Color32::from_rgb(0, 160, 190),
        Color32::from_rgb(150, 90, 20),
        Color32::from_rgb(120, 60, 200),
        Color32::from_rgb(210, 170, 0),
        Color32::from_rgb(220, 40, 40),
        Color32::from_rgb(90, 150, 30),
        Color32::from_rgb(240, 120, 170),
        Color32::from_rgb(60, 120, 150),
    ];
    P[i % P.len()]
}

/// The heat colour for a normalised pheromone `v` in [0, 1].
pub fn heat(v: f32) -> Color32 {
    const STOPS: [(f32, [f32; 3]); 4] = [
        (0.0, [255.0, 250.0, 205.0]),
        (0.35, [255.0, 205.0, 60.0]),
        (0.7, [240.0, 100.0, 20.0]),
        (1.0, [170.0, 0.0, 30.0]),
    ];
    super::plots::ramp(&STOPS, v)
}
