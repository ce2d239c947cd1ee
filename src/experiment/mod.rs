//! experiment (work in progress).
