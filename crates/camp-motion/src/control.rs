//! The motion-control layer's interface: what a robot's controller knows at a sample
//! ([`Sense`]) and the speed it asks for ([`MotionController`]), with the reference follower
//! ([`Follow`]) and the controllers of chapters 3-5 ([`fading`]). The mission's simulator
//! (camp-mission) drives any of them, and its connectivity guard overrules any step that would
//! break the group's connectivity or the tracking bound.

pub mod fading;

/// What a robot's motion controller knows at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sense {
    /// Since the start, s.
    pub time_s: f64,
    /// Until the next sample, s.
    pub dt_s: f64,
    /// How far along its path it is, m.
    pub position_m: f64,
    /// The speed it held over the last step, m/s (negative: backwards).
    pub speed: f64,
    /// Where its reference is, m.
    pub reference_m: f64,
    /// How fast its reference moves along the path until the next sample, m/s (negative:
    /// backwards).
    pub reference_speed: f64,
    /// The fastest its reference ever moves, m/s.
    pub nominal_speed: f64,
    /// Its top speed, above `nominal_speed`, m/s.
    pub max_speed: f64,
    /// The SNR of the link to the base station where it stands (linear).
    pub snr: f64,
}

impl Sense {
    /// How far it is ahead of its reference, m (negative: behind): the tracking error
    /// `Delta` of chapters 3-5.
    pub fn lead_m(&self) -> f64 {
        self.position_m - self.reference_m
    }
}

/// The motion-control layer of one robot: its speed along its path until the next sample.
/// Coordinated plans may send a robot back along its path for a while, so speeds are signed.
pub trait MotionController {
    /// The speed to hold until the next sample, m/s (negative: backwards along the path),
    /// within `sense.max_speed` either way.
    fn speed(&mut self, sense: &Sense) -> f64;
}

/// Tracks the reference: its speed, plus the whole position error if that can be closed in
/// one sample, else the top speed's margin over the nominal one toward the reference. The
/// error shrinks by that margin every sample until it is closed exactly, and never exceeds
/// the top speed; this is also the escape the mission's connectivity guard keeps in
/// reserve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Follow;

impl MotionController for Follow {
    fn speed(&mut self, s: &Sense) -> f64 {
        let margin = s.max_speed - s.nominal_speed;
        s.reference_speed + ((s.reference_m - s.position_m) / s.dt_s).clamp(-margin, margin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn follow_closes_the_error_at_the_top_speed_margin_and_lands_on_the_reference() {
        let sense = Sense {
            time_s: 0.0,
            dt_s: 0.1,
            position_m: 1.0,
            speed: 0.0,
            reference_m: 1.5,
            reference_speed: 0.2,
            nominal_speed: 0.3,
            max_speed: 0.6,
            snr: 1.0,
        };
        assert!(
            (Follow.speed(&sense) - 0.5).abs() < 1e-12,
            "0.2 + 0.3 margin"
        );
        let close = Sense {
            position_m: 1.48,
            ..sense
        };
        // 0.02 m in 0.1 s on top of the reference's 0.2 m/s: it lands on the reference.
        assert!((Follow.speed(&close) - 0.4).abs() < 1e-12);
        let ahead = Sense {
            position_m: 2.0,
            reference_speed: -0.3,
            ..sense
        };
        assert!(
            (Follow.speed(&ahead) + 0.6).abs() < 1e-12,
            "the top speed, backwards"
        );
    }
}
