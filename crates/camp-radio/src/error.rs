use thiserror::Error;

/// A parameter of a radio model that is out of its domain.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RadioError {
    /// A named parameter has a value outside its valid range.
    #[error("{name} = {value} is invalid: {expected}")]
    InvalidParameter {
        /// The parameter's name, as in the thesis or the CLI (`m`, `omega`, `rho`, ...).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What a valid value looks like.
        expected: &'static str,
    },
    /// Too few samples to estimate a distribution.
    #[error("need at least {needed} samples with some spread to fit, got {found}")]
    TooFewSamples {
        /// The minimum number of samples.
        needed: usize,
        /// How many were given.
        found: usize,
    },
}

impl RadioError {
    /// Checks `ok` and otherwise reports `name = value` as invalid.
    pub(crate) fn check(
        ok: bool,
        name: &'static str,
        value: f64,
        expected: &'static str,
    ) -> Result<(), RadioError> {
        if ok {
            Ok(())
        } else {
            Err(RadioError::InvalidParameter {
                name,
                value,
                expected,
            })
        }
    }
}

/// A library's complaint about parameter `name`, in a front end's words: `names` maps the
/// library's parameter names (`delta_max`) to what the front end calls them (a flag
/// `--delta-max`, a Python argument), for the parameter itself and for every whole word of
/// two or more letters in `expected`. Returns the parameter's front-end name and the renamed
/// expectation.
pub fn renamed(name: &str, expected: &str, names: &[(&str, &str)]) -> (String, String) {
    let own = names
        .iter()
        .find(|(n, _)| *n == name)
        .map_or(name, |(_, f)| *f);
    let expected = names
        .iter()
        .filter(|(n, _)| n.len() > 1)
        .fold(expected.to_string(), |text, (n, f)| {
            replace_word(&text, n, f)
        });
    (own.to_string(), expected)
}

/// `text` with every whole-word `word` (not inside a longer identifier) replaced by `with`.
fn replace_word(text: &str, word: &str, with: &str) -> String {
    let is_ident = |c: char| c.is_alphanumeric() || c == '_';
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(word) {
        let before = rest[..at].chars().last().or_else(|| out.chars().last());
        let after = rest[at + word.len()..].chars().next();
        out += &rest[..at];
        if before.is_some_and(is_ident) || after.is_some_and(is_ident) {
            out += word;
        } else {
            out += with;
        }
        rest = &rest[at + word.len()..];
    }
    out + rest
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn library_names_become_the_front_ends() {
        let names = [("v_ref", "--v-ref"), ("v_max", "--v-max")];
        assert_eq!(
            renamed(
                "v_ref",
                "a speed > 0 and below v_max = 1 m/s (not v_max_2)",
                &names
            ),
            (
                "--v-ref".to_string(),
                "a speed > 0 and below --v-max = 1 m/s (not v_max_2)".to_string()
            )
        );
        assert_eq!(
            replace_word("delta_max, delta", "delta", "--delta"),
            "delta_max, --delta"
        );
        assert_eq!(replace_word("(tau_d)", "tau_d", "--tau-d"), "(--tau-d)");
    }
}
