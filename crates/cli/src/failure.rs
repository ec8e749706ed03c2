//! Why a subcommand failed, and the exit code that goes with it: the one convention every binary
//! follows (0 ok, 1 failure, 2 bad input).

/// Why a subcommand failed, with the exit code that goes with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Failure {
    /// Bad input: an unreadable or invalid file, a bad scene, bad arguments. Exit code 2.
    BadInput(String),
    /// Anything else: no adapter, an output that exists, a failed write. Exit code 1.
    Failed(String),
}

impl Failure {
    /// A library error's message, as bad input (exit 2) when `bad_input` says the user's input
    /// caused it, else as a failure (exit 1): the one mapping every subcommand uses.
    pub fn of(bad_input: bool, error: &dyn std::error::Error) -> Failure {
        if bad_input {
            Failure::BadInput(error.to_string())
        } else {
            Failure::Failed(error.to_string())
        }
    }

    /// The process exit code: 2 for bad input, 1 for other failures.
    pub fn exit_code(&self) -> u8 {
        match self {
            Failure::BadInput(_) => 2,
            Failure::Failed(_) => 1,
        }
    }

    /// The message for stderr.
    pub fn message(&self) -> &str {
        match self {
            Failure::BadInput(m) | Failure::Failed(m) => m,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes_follow_the_convention() {
        assert_eq!(Failure::BadInput("x".into()).exit_code(), 2);
        assert_eq!(Failure::Failed("y".into()).exit_code(), 1);
        assert_eq!(Failure::Failed("y".into()).message(), "y");
    }
}
