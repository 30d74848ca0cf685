//! The simulated Boe-Bot's side sensors (protocol version 2, `SIDE`): one beam to each side,
//! at the true heading ∓ 90°, modelled like the front IR: the same range (counted from the
//! body's edge), the same samples half a contact grace apart, the first point the world calls
//! blocked, no noise, whole cm.

use std::f64::consts::FRAC_PI_2;

use super::SimRobot;
use crate::robot::protocol::{MAX_SIDE_CM, SideReadings};

impl SimRobot {
    /// What the side sensors see now, with the odometry pose the robot reports it from.
    pub(super) fn side_readings(&self) -> SideReadings {
        SideReadings {
            x_cm: self.odo.x.round() as i32,
            y_cm: self.odo.y.round() as i32,
            heading_deg: (self.odo.theta.to_degrees().round() as i32).rem_euclid(360),
            left_cm: self.side_range(self.truth.theta - FRAC_PI_2),
            right_cm: self.side_range(self.truth.theta + FRAC_PI_2),
        }
    }

    /// The range from the body's centre to the first blocked point along `bearing` (radians,
    /// map frame) within the IR range beyond the body, whole cm; `None` when there is none.
    fn side_range(&self, bearing: f64) -> Option<u16> {
        let reach = self.cfg.body_radius_cm + self.cfg.sensor_range_cm;
        let step = self.grace() / 2.0;
        let (dx, dy) = (bearing.cos(), bearing.sin());
        let mut s = step;
        while s <= reach {
            if self.world_blocked(self.truth.x + s * dx, self.truth.y + s * dy) {
                return Some((s.round() as u16).min(MAX_SIDE_CM));
            }
            s += step;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::GridMap;
    use crate::robot::sim::SimConfig;

    #[test]
    fn sees_a_wall_on_one_side_only() {
        // 20 × 20 cells of 4 cm; a wall along row 2 (y 8..12 cm), the robot at (40, 22) facing
        // +x: its left (−y) sees the wall's face at y = 12, 10 cm away (met a few mm inside it);
        // its right sees nothing within 12 cm (the map's edge is at y = 80).
        let mut world = GridMap::new(20, 20).expect("valid size");
        for x in 0..20 {
            world.set_obstacle((x, 2), true);
        }
        let mut cfg = SimConfig::new(world);
        cfg.start = (10, 5);
        let mut robot = SimRobot::new(cfg);
        robot.truth = super::super::Pose { x: 40.0, y: 22.0, theta: 0.0 };
        robot.odo = super::super::Pose { x: 41.0, y: 21.0, theta: 0.0 };
        let s = robot.side_readings();
        assert_eq!((s.x_cm, s.y_cm, s.heading_deg), (41, 21, 0));
        assert!(matches!(s.left_cm, Some(10..=11)), "{s:?}");
        assert_eq!(s.right_cm, None);
        // Turned to face −x, the wall is on its right; a body of 5 cm does not change the range
        // from the centre, only how far it reaches (12 cm beyond the body: the far edge too).
        robot.truth.theta = std::f64::consts::PI;
        let s = robot.side_readings();
        assert!(s.left_cm.is_none() && matches!(s.right_cm, Some(10..=11)), "{s:?}");
        robot.cfg.body_radius_cm = 5.0;
        robot.truth.y = 64.0;
        let s = robot.side_readings();
        assert!(matches!(s.left_cm, Some(16..=17)), "{s:?}");
    }
}
