//! The physical layer of camp (thesis chapter 2): what a robot's radio sees.
//!
//! Everything the motion planners above optimise is an expectation over the radio channel, so
//! this crate holds the channel model and nothing else; it knows nothing of robots or motion.
//!
//! - [`Nakagami`]: the SNR distribution of multipath fading (2.5)-(2.7), Rayleigh being `m = 1`,
//!   and [`SnrDistribution`], the interface every SNR distribution in camp implements, with an
//!   accurate [`expectation`] of any utility under it (2.2).
//! - [`correlation`]: the spatial power correlation `J0(2 pi delta / lambda)^2` (2.8) and the
//!   exponential approximation `rho^|i-j|`.
//! - [`utility`]: link capacity and QPSK throughput (2.3), with their inverses.
//! - [`link`]: link budgets (log-distance path loss, noise floor) and the Tmote Sky preset.
//! - [`field`]: static fading fields, deterministic once drawn, along a path and in the plane.
//! - [`markov`] and [`diversity`]: exponentially correlated Nakagami samples as a Markov chain,
//!   and the distribution of the best of N samples (selection diversity).
//! - [`trace`]: reading measured RSS traces and fitting them as in Table 3.3.
//!
//! SNR is linear everywhere in this API; decibels appear only through [`units`].
//!
//! What Rayleigh fading costs a link on average, and what standing at a good spot gains:
//!
//! ```
//! use camp_radio::utility::{Capacity, Utility};
//! use camp_radio::{Nakagami, expectation, units};
//!
//! let fading = Nakagami::rayleigh(units::from_db(10.0))?; // mean SNR 10 dB
//! let capacity = Capacity::new(1.0)?; // bit/s per Hz of bandwidth
//! let average = expectation(&fading, |g| capacity.value(g)).value;
//! assert!(average < capacity.value(units::from_db(10.0))); // Jensen: fading costs capacity
//! // The best spot of every ten: the SNR a robot exceeds there one time in ten.
//! let good = fading.quantile(0.9);
//! assert!(capacity.value(good) > 1.5 * average);
//! # Ok::<(), camp_radio::RadioError>(())
//! ```

pub mod correlation;
pub mod distribution;
pub mod diversity;
mod error;
pub mod field;
pub mod limits;
pub mod link;
pub mod markov;
mod nakagami;
pub mod quadrature;
mod special;
pub mod stats;
pub mod trace;
pub mod units;
pub mod utility;

pub use distribution::{SnrDistribution, expectation, expectation_split};
pub use error::{RadioError, renamed};
pub use nakagami::Nakagami;
