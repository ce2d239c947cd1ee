//! controller (work in progress).
