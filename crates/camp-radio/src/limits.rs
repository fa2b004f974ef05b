//! What front ends (the CLI's flags, the Python package's arguments) accept for the radio
//! layer: beyond these the numbers overflow or a run takes more than seconds. One place, so
//! that every front end refuses the same values.

/// Levels beyond this many dB are typing errors, not radio links.
pub const MAX_DB: f64 = 300.0;

/// The most rows a simulated trace may have (10 km at lambda/12, about 40 MB of CSV, written
/// in a second or two).
pub const MAX_ROWS: f64 = 1e6;

/// The most scatterer evaluations a simulated trace may take (rows times scatterers of the
/// sum of sinusoids): about two seconds.
pub const MAX_WAVE_EVALUATIONS: f64 = 1e8;

/// More scatterers than this only cost memory and time.
pub const MAX_SCATTERERS: usize = 100_000;

/// The longest path, distance or window, m.
pub const MAX_LENGTH_M: f64 = 1e6;

/// The shortest distance from the base station and shadowing decorrelation, m: closer, the
/// path loss and the shadowing's features overflow.
pub const MIN_DISTANCE_M: f64 = 1e-3;

/// The slowest driving speed of a simulated trace, m/s: slower, the times overflow.
pub const MIN_SPEED: f64 = 1e-6;

/// The largest spread of shadowing or measurement noise, dB.
pub const MAX_SPREAD_DB: f64 = 50.0;

/// The largest path-loss exponent (free space is 2, indoor up to about 6).
pub const MAX_PATH_LOSS_EXPONENT: f64 = 10.0;
