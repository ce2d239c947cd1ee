//! qp (work in progress).
