//! What front ends (the CLI's flags, the Python package's arguments) accept for chapters 3-5's
//! experiments: beyond these a run takes more than a minute or its numbers overflow. One
//! place, so that every front end refuses the same values.

/// The fastest speed, m/s.
pub const MAX_SPEED: f64 = 100.0;

/// The longest tracking bound or sample spacing of chapter 3, m (the horizon's limits refuse
/// most such bounds long before).
pub const MAX_LENGTH_M: f64 = 1e3;

/// The most samples a simulated chapter 3 trajectory may draw: a few seconds over the sum of
/// sinusoids, and as many rows of CSV.
pub const MAX_TRAJECTORY_SAMPLES: f64 = 2e6;

/// The most a chapter 3 curve may simulate, in sparse samples (trials x samples x points, a
/// dense point counting [`crate::stopping::DENSE_SAMPLE_COST`] times): about a minute on two
/// cores, three times the default run (1.8e8).
pub const MAX_SIMULATION_COST: f64 = 6e8;

/// The longest drive time tau_d of chapter 4, s.
pub const MAX_TAU_S: f64 = 1e4;

/// The largest stop-length variance sigma^2 of chapter 4, s^2.
pub const MAX_SIGMA2: f64 = 1e8;

/// The longest chapter 4 run, m (Table 4.1 drives 5 km).
pub const MAX_DISTANCE_M: f64 = 1e5;

/// The farthest a chapter 4 step response may start from its reference, m.
pub const MAX_START_M: f64 = 1e6;

/// The most field samples Table 4.1 may draw in all its runs: a few seconds (the default table
/// draws 1.6e6).
pub const MAX_TABLE_SAMPLES: f64 = 5e6;
