//! ocp (work in progress).
