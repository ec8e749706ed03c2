//! End-to-end tests for gonio live in `tests/`; this library only holds shared helpers.
