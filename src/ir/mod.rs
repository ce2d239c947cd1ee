//! ir (work in progress).
